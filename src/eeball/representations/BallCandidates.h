#pragma once
// Ball hypotheses of the current image, best first, at most maxCandidates
// (BallCandidateProvider). The CNN classifies them in this order.
#include <cstdint>
#include <vector>

struct BallCandidate
{
  enum class Source : uint8_t { scanline = 0, prediction = 1 };
  float x = 0.f;           ///< centre in the image, px (continuous; pixel i covers [i, i+1))
  float y = 0.f;
  float radius = 0.f;      ///< expected ball radius at (x, y), px, from CameraMatrix/CameraInfo
  float score = 0.f;       ///< plausibility, 0..1 (prediction: 1)
  Source source = Source::scanline;
};

inline const char* sourceName(BallCandidate::Source s)
{
  return s == BallCandidate::Source::prediction ? "prediction" : "scanline";
}

struct BallCandidates
{
  std::vector<BallCandidate> candidates;  ///< ordered by plausibility; capacity reused across frames
  int rawCount = 0;                       ///< hypotheses before merging and capping (diagnostics)
};
