#pragma once
// How a ball on the ground moves between two times, one home for the ball model
// (BallModelProvider) and for its prediction into the image (BallPredictionProvider):
// rolling friction against the velocity until it stops, white-acceleration process noise, and the
// robot's own motion from odometry (the state moved into the robot frame of the later pose).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace eeball::modeling
{
/// Moves (position, velocity, covariance over (x, y, vx, vy)) on by dt seconds: a rolling ball decelerates at
/// friction (m/s^2) until it stops and then lies still; the covariance is propagated with the Jacobian of exactly
/// that motion, plus white-acceleration noise of std accelerationNoise (m/s^2).
inline void propagateBall(Eigen::Vector2d& position, Eigen::Vector2d& velocity, Eigen::Matrix4d& covariance, double dt,
                          double friction, double accelerationNoise)
{
  if(dt <= 0)
    return;
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;  // constant velocity (and a ball at rest: how a kick would show up)
  const double speed = velocity.norm();
  const double a = friction;
  if(a <= 0.0 || speed <= 0.0)
    position += dt * velocity;
  else if(speed > a * dt)
  {
    // rolling on through dt: p' = p + v dt - a dt^2/2 v/|v|,  v' = v - a dt v/|v|
    const Eigen::Vector2d dir = velocity / speed;
    const Eigen::Matrix2d across = (Eigen::Matrix2d::Identity() - dir * dir.transpose()) / speed;  // d(v/|v|)/dv
    position += dt * velocity - 0.5 * a * dt * dt * dir;
    velocity -= a * dt * dir;
    f.topRightCorner<2, 2>() = dt * Eigen::Matrix2d::Identity() - 0.5 * a * dt * dt * across;
    f.bottomRightCorner<2, 2>() = Eigen::Matrix2d::Identity() - a * dt * across;
  }
  else
  {
    // stops within dt, after |v|/a, having rolled |v|^2/(2a); then it lies still. The covariance
    // keeps the constant-velocity form: a ball at rest may be kicked at any time.
    position += (0.5 * speed / a) * velocity;
    velocity.setZero();
  }
  const double q = accelerationNoise * accelerationNoise;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  Eigen::Matrix4d qm = Eigen::Matrix4d::Zero();
  qm(0, 0) = qm(1, 1) = q * dt3 / 3.0;
  qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = q * dt2 / 2.0;
  qm(2, 2) = qm(3, 3) = q * dt;
  covariance = f * covariance * f.transpose() + qm;
}

/// Moves the state into the robot frame after the robot walked `step` (in its earlier frame, m) and turned by
/// `turn` (rad): p' = R(-turn)(p - step), v' = R(-turn) v; the odometry's own error (translationNoise per m
/// walked, rotationNoise per rad turned) is added to the position covariance.
inline void applyRobotMotion(Eigen::Vector2d& position, Eigen::Vector2d& velocity, Eigen::Matrix4d& covariance,
                             const Eigen::Vector2d& step, double turn, double translationNoise, double rotationNoise)
{
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(-turn).toRotationMatrix();
  position = r * (position - step);
  velocity = r * velocity;
  Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
  j.topLeftCorner<2, 2>() = j.bottomRightCorner<2, 2>() = r;
  covariance = j * covariance * j.transpose();
  const double st = translationNoise * step.norm(), sr = rotationNoise * std::fabs(turn);
  const Eigen::Vector2d across(-position.y(), position.x());  // d p / d theta
  covariance.topLeftCorner<2, 2>() += st * st * Eigen::Matrix2d::Identity() + sr * sr * across * across.transpose();
}
} // namespace eeball::modeling
