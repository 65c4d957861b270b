#pragma once
// Classifies the ball candidates' patches with the early-exit CNN, in
// candidate order, and stops at the first accepted ball (the paper's rule: one
// ball per frame, so a high-precision accept ends the search). Stage 1 runs on
// every candidate (in growing batches, stage1Batch); stage 2 only where the exit does
// not reject. Patches are asked for (BallPatches::pixels) only as far as the search goes. The network's
// ball centre is mapped back through the patch transform, the radius comes
// from the camera geometry at that position, and the ball is projected onto
// the plane z = ballRadius to give its position relative to the robot.
// With mirrorCheck, a candidate whose confidence reaches mirrorGate is scored
// again on its mirror image (columns reversed: a ball is symmetric, a robot's
// foot seen from one side mostly is not) and accepted when the mean of the two
// confidences reaches mirrorAcceptThreshold; below the gate it is rejected. One
// more pass per candidate that comes close (0.38 per camera frame on the
// simulator's calibration frames, README "Operating point").
// With a BallPrediction of weight w > 0, a candidate whose centre and whose network ball centre both lie
// within the prediction's gate is accepted from the threshold accept - w * (accept - predictionAcceptThreshold)
// on (the percept is then marked byPrediction when it stayed below the plain threshold), and stage 2 runs on
// it even where the exit would reject (predictionSkipsExit). predictionGateRadii > 0 bounds that gate by the
// predicted ball's size: a far ball's prediction is uncertain by more pixels than the ball is wide, and an
// unbounded gate lowers the threshold for whatever lies beside it. docs/tracking.md: how the defaults were chosen.
#include <array>
#include <cstdint>
#include <memory>

#include "eeball/cnn/BallNetwork.h"
#include "eeball/framework/Module.h"
#include "eeball/representations/BallCandidateDecisions.h"
#include "eeball/representations/BallSpecification.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPercept.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"

MODULE(EarlyExitBallDetector,
  REQUIRES(Image),
  REQUIRES(CameraInfo),
  REQUIRES(CameraMatrix),
  REQUIRES(BallCandidates),
  REQUIRES(BallPatches),
  USES(BallPrediction),    // this frame's: BallCandidates, built from it, comes first
  PROVIDES(BallPercept),
  PROVIDES(BallCandidateDecisions),
  PARAMETER(std::string, stage1Model, "config/models/ball_stage1.eenn"),
  PARAMETER(std::string, stage2Model, "config/models/ball_stage2.eenn"),
  PARAMETER(std::string, level, "auto"),                // auto | scalar | sse42 | avx2 | neon
  PARAMETER(bool, useEarlyExit, true),                  // false: the full CNN on every candidate
  PARAMETER(int, stage1Batch, 8, 1, 64),                // largest stage-1 batch (1: one candidate at a time)
  PARAMETER(double, acceptThreshold, -1.0, -1.0, 1.0),  // < 0: the threshold stored in the model file
  PARAMETER(double, exitThreshold, -1.0, -1.0, 1.0),    // < 0: the threshold stored in the model file
  PARAMETER(bool, mirrorCheck, false),                  // a second look at the mirrored patch (below)
  PARAMETER(double, mirrorGate, 0.45, 0.0, 1.0),        // confidence from which the mirror image is scored
  PARAMETER(double, mirrorAcceptThreshold, -1.0, -1.0, 1.0),  // on the mean of the two; < 0: acceptThreshold's
  PARAMETER(double, predictionAcceptThreshold, 0.4, -1.0, 1.0),  // inside a confirmed prediction; < 0: no lowering
  PARAMETER(bool, predictionSkipsExit, true),           // inside a confirmed prediction stage 2 always runs
  PARAMETER(double, predictionGateRadii, 1.0, 0.0, 20.0),  // > 0: that gate at most this many predicted ball radii (0: unbounded)
  PARAMETER(double, ballRadius, BallSpecification::radius, 0.01, 1.0));  // m (config/ball.toml)

class EarlyExitBallDetector : public EarlyExitBallDetectorBase
{
public:
  /// Loads (once per process) and shares the networks between module instances.
  static std::shared_ptr<const eeball::cnn::BallNetwork> sharedNetwork(const std::string& stage1, const std::string& stage2,
                                                               const std::string& level);
private:
  void init() override;
  void update(BallPercept& percept) override;
  void update(BallCandidateDecisions& decisions) override;

  std::shared_ptr<const eeball::cnn::BallNetwork> network_;
  eeball::cnn::Scratch scratch_;  ///< per module instance, i.e. per camera
  eeball::cnn::FeatureBatch batch_{64};  ///< stage-1 features of the current batch
  std::array<const uint8_t*, 64> batchPatches_{};
  float accept_ = 0.5f;
  float exit_ = 0.5f;
  float mirrorGate_ = 0.45f;
  float mirrorAccept_ = 0.5f;
  float predictionAccept_ = -1.f;
  alignas(32) std::array<uint8_t, 32 * 32 * 3> mirrored_{};  ///< the mirror image of the patch looked at again
  BallCandidateDecisions decisions_;  ///< filled during update(BallPercept&), handed over after
};
