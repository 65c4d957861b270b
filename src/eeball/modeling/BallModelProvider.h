#pragma once
// Kalman filter of the ball on the ground plane, in robot-relative coordinates, fed by the
// percepts of both cameras (docs/ball-model.md).
//
// - Robot motion: before each prediction the state (position, velocity, covariance) is moved
//   by the odometry delta since the previous update, p' = R(-dθ)(p - d) and v' = R(-dθ) v, with
//   d the translation expressed in the previous robot frame, so a ball that lies still stays
//   put in field terms while the robot walks or turns. Without odometry (no ROBOT_STATE, old
//   logs) nothing is moved: a robot-relative constant-velocity model as before.
// - Rolling friction: a rolling ball decelerates at rollingFriction (m/s^2) against its
//   velocity until it stops, and a stopped ball stays stopped; the covariance is propagated
//   with the Jacobian of exactly that motion.
// Percepts that do not fit the prediction are gated out (and a run of them restarts the
// track: the ball was kicked or the percept stream changed); while the ball is unseen the
// covariance grows, and after the timeout it is lost.
#include "eeball/framework/Module.h"
#include "eeball/representations/BallModel.h"
#include "eeball/representations/BallPerceptInput.h"
#include "eeball/representations/RobotOdometry.h"

MODULE(BallModelProvider,
  REQUIRES(BallPerceptInput),
  REQUIRES(RobotOdometry),
  PROVIDES(BallModel),
  PARAMETER(double, accelerationNoise, 0.4, 0.0, 100.0),       // m/s^2, white-acceleration process noise (beyond friction)
  PARAMETER(double, measurementNoiseBase, 0.02, 1e-4, 10.0),   // m, percept position std at the robot
  PARAMETER(double, measurementNoisePerMeter, 0.04, 0.0, 10.0),// m per m of distance
  PARAMETER(double, initialVelocityStd, 1.0, 0.01, 100.0),     // m/s, for a new track
  PARAMETER(double, gateChi2, 13.8, 0.1, 1e6),                 // squared Mahalanobis distance (99.9 % for 2 dof)
  PARAMETER(int, resetAfterOutliers, 4, 1, 1000),              // consecutive outliers that restart the track
  PARAMETER(double, timeoutSeconds, 2.0, 0.05, 3600.0),        // unseen this long: lost
  PARAMETER(double, maxSpeed, 10.0, 0.1, 100.0),               // m/s, velocity estimates are clipped to this
  PARAMETER(double, rollingFriction, 0.35, 0.0, 10.0),         // m/s^2, deceleration of a rolling ball (0: constant velocity)
  PARAMETER(bool, useOdometry, true),                          // compensate the robot's motion (RobotOdometry)
  PARAMETER(double, odometryTranslationNoise, 0.05, 0.0, 1.0), // std of the odometry's translation, per m walked
  PARAMETER(double, odometryRotationNoise, 0.05, 0.0, 1.0),    // std of the odometry's rotation, per rad turned
  PARAMETER(double, maxOdometryStep, 0.5, 0.0, 100.0),         // m between two updates; more is a jump, not applied
  PARAMETER(double, maxOdometryTurn, 1.5, 0.0, 10.0));         // rad between two updates; more is a jump, not applied

class BallModelProvider : public BallModelProviderBase
{
public:
  /// Deltas applied and jumps refused so far (for tests and diagnostics).
  int odometryUpdates() const { return odometryUpdates_; }
  int odometryJumps() const { return odometryJumps_; }

private:
  void update(BallModel& model) override;
  void predict(BallModel& model, double dt) const;
  /// Moves the state into the robot frame of theRobotOdometry; remembers it as the reference.
  void compensateOdometry(BallModel& model);
  void startTrack(BallModel& model, const Eigen::Vector2d& position, double measurementVariance) const;
  double measurementVariance(const Eigen::Vector2d& position) const;

  int consecutiveOutliers_ = 0;
  bool hasReference_ = false;     ///< reference_ is the odometry the state is expressed in
  RobotOdometry reference_;
  int odometryUpdates_ = 0;
  int odometryJumps_ = 0;
};
