#pragma once
// What the detector decided for each candidate of the current frame, in
// candidate order (the debug record behind BALL_CANDIDATES).
#include <cstdint>
#include <vector>

struct BallCandidateDecision
{
  enum class Decision : int8_t { notRun = 0, earlyExit = 1, rejected = 2, accepted = 3 };
  Decision decision = Decision::notRun;
  float exitConfidence = -1.f;  ///< stage-1 exit output, -1 when not run
  float confidence = -1.f;      ///< final confidence, -1 when not run; with the detector's mirrorCheck the
                                ///< mean with the mirror image's where the candidate reached the gate
  float ballX = 0.f;            ///< network's ball centre mapped to the image (when stage 2 ran)
  float ballY = 0.f;
};

struct BallCandidateDecisions
{
  std::vector<BallCandidateDecision> decisions;  ///< capacity reused across frames
};
