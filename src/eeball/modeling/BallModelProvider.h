#pragma once
// Constant-velocity Kalman filter of the ball on the ground plane, in
// robot-relative coordinates, fed by the percepts of both cameras. Percepts
// that do not fit the prediction are gated out (and a run of them restarts
// the track: the ball was kicked or the percept stream changed); while the
// ball is unseen the covariance grows, and after the timeout it is lost.
// The robot's own motion is not compensated (no odometry on the bus yet).
#include "eeball/framework/Module.h"
#include "eeball/representations/BallModel.h"
#include "eeball/representations/BallPerceptInput.h"

MODULE(BallModelProvider,
  REQUIRES(BallPerceptInput),
  PROVIDES(BallModel),
  PARAMETER(double, accelerationNoise, 0.7, 0.0, 100.0),       // m/s^2, white-acceleration process noise
  PARAMETER(double, measurementNoiseBase, 0.02, 1e-4, 10.0),   // m, percept position std at the robot
  PARAMETER(double, measurementNoisePerMeter, 0.04, 0.0, 10.0),// m per m of distance
  PARAMETER(double, initialVelocityStd, 1.0, 0.01, 100.0),     // m/s, for a new track
  PARAMETER(double, gateChi2, 13.8, 0.1, 1e6),                 // squared Mahalanobis distance (99.9 % for 2 dof)
  PARAMETER(int, resetAfterOutliers, 4, 1, 1000),              // consecutive outliers that restart the track
  PARAMETER(double, timeoutSeconds, 2.0, 0.05, 3600.0),        // unseen this long: lost
  PARAMETER(double, maxSpeed, 10.0, 0.1, 100.0));              // m/s, velocity estimates are clipped to this

class BallModelProvider : public BallModelProviderBase
{
  void update(BallModel& model) override;
  void predict(BallModel& model, double dt) const;
  void startTrack(BallModel& model, const Eigen::Vector2d& position, double measurementVariance) const;
  double measurementVariance(const Eigen::Vector2d& position) const;

  int consecutiveOutliers_ = 0;
};
