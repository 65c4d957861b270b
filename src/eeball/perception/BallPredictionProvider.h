#pragma once
// The ball model's ball in the current image (BallPrediction): the model (IncomingBallModel, the
// localization process's BALL_MODEL) is propagated from its own time to the image's capture time
// (rolling friction and process noise as in the ball model, eeball/modeling/BallMotion.h; the robot's
// motion in between from the odometry of RobotStates), projected with this image's CameraMatrix to a
// centre and radius, and its position covariance through the projection's Jacobian to an image-space
// uncertainty. Invalid without a model, when the ball was unseen too long, when the model stream is stale,
// or when the centre falls outside this image.
//
// The weight (how far the detector may lower its threshold inside the prediction's gate) guards against a
// false positive that feeds itself: it is 0 unless the process's own accepts at the plain threshold
// (BallEvidence, never those that needed the prediction) confirmed the ball recently, at least
// minIndependentAccepts within confirmWindowMs, and it decays linearly to 0 over evidenceDecayMs after the
// newest of them. A too uncertain prediction (sigma above maxWeightSigmaPx) keeps its box but gets weight 0.
#include "eeball/framework/Module.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/IncomingBallModel.h"
#include "eeball/representations/RobotStates.h"

MODULE(BallPredictionProvider,
  REQUIRES(Image),
  REQUIRES(CameraInfo),
  REQUIRES(CameraMatrix),
  USES(IncomingBallModel),                                    // written by the process; none: no prediction
  USES(RobotStates),                                          // odometry; none: the robot's motion is not compensated
  PROVIDES(BallPrediction),
  PARAMETER(bool, enabled, true),                             // false: never a prediction (every frame on its own)
  PARAMETER(double, maxUnseenMs, 1500.0, 0.0, 60000.0),       // the model's last percept older than this: none
  PARAMETER(double, maxModelAgeMs, 300.0, 0.0, 10000.0),      // the model's estimate older than the image by more: stale stream
  PARAMETER(double, rollingFriction, 0.35, 0.0, 10.0),        // m/s^2, as BallModelProvider
  PARAMETER(double, accelerationNoise, 0.4, 0.0, 100.0),      // m/s^2, as BallModelProvider
  PARAMETER(double, odometryTranslationNoise, 0.05, 0.0, 1.0),// per m walked, as BallModelProvider
  PARAMETER(double, odometryRotationNoise, 0.05, 0.0, 1.0),   // per rad turned, as BallModelProvider
  PARAMETER(int, odometryMaxAgeUs, 100000, 0, 10000000),      // robot states further from both times: no compensation
  PARAMETER(double, minSigmaPx, 2.0, 0.0, 1000.0),            // floor of the image-space uncertainty
  PARAMETER(double, gateSigmas, 3.0, 0.0, 100.0),             // gate = gateSigmas * sigma
  PARAMETER(double, maxWeightSigmaPx, 25.0, 0.0, 10000.0),    // more uncertain: a box only (weight 0)
  PARAMETER(int, minIndependentAccepts, 2, 1, 8),             // plain-threshold accepts that confirm the ball ...
  PARAMETER(double, confirmWindowMs, 1000.0, 0.0, 60000.0),   // ... within this window before the newest of them
  PARAMETER(double, evidenceDecayMs, 1000.0, 1.0, 60000.0),   // the weight falls from 1 to 0 over this after it
  PARAMETER(double, ballRadius, 0.05, 0.01, 1.0));            // m

class BallPredictionProvider : public BallPredictionProviderBase
{
  void update(BallPrediction& prediction) override;
};
