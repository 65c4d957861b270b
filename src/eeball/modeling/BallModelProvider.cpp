#include "eeball/modeling/BallModelProvider.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

void BallModelProvider::predict(BallModel& model, double dt) const
{
  if(dt <= 0)
    return;
  // f: the Jacobian of the motion over dt with respect to (x, y, vx, vy)
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;  // constant velocity (and a ball at rest: how a kick would show up)
  const double speed = model.velocity.norm();
  const double a = rollingFriction;
  if(a <= 0.0 || speed <= 0.0)
    model.position += dt * model.velocity;
  else if(speed > a * dt)
  {
    // rolling on through dt: p' = p + v dt - a dt^2/2 v/|v|,  v' = v - a dt v/|v|
    const Eigen::Vector2d dir = model.velocity / speed;
    const Eigen::Matrix2d across = (Eigen::Matrix2d::Identity() - dir * dir.transpose()) / speed;  // d(v/|v|)/dv
    model.position += dt * model.velocity - 0.5 * a * dt * dt * dir;
    model.velocity -= a * dt * dir;
    f.topRightCorner<2, 2>() = dt * Eigen::Matrix2d::Identity() - 0.5 * a * dt * dt * across;
    f.bottomRightCorner<2, 2>() = Eigen::Matrix2d::Identity() - a * dt * across;
  }
  else
  {
    // stops within dt, after |v|/a, having rolled |v|^2/(2a); then it lies still. The covariance
    // keeps the constant-velocity form: a ball at rest may be kicked at any time.
    model.position += (0.5 * speed / a) * model.velocity;
    model.velocity.setZero();
  }
  const double q = accelerationNoise * accelerationNoise;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  Eigen::Matrix4d qm = Eigen::Matrix4d::Zero();
  qm(0, 0) = qm(1, 1) = q * dt3 / 3.0;
  qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = q * dt2 / 2.0;
  qm(2, 2) = qm(3, 3) = q * dt;
  model.covariance = f * model.covariance * f.transpose() + qm;
}

void BallModelProvider::compensateOdometry(BallModel& model)
{
  const RobotOdometry& o = theRobotOdometry;
  if(!useOdometry || !o.valid || !o.translation.allFinite() || !std::isfinite(o.rotation))
  {
    hasReference_ = false;  // a gap: the state is not tied to any odometry pose any more
    return;
  }
  if(hasReference_ && o.segment == reference_.segment && o.utime < reference_.utime)
    return;  // older than the pose the state is in: keep that one
  if(hasReference_ && o.segment == reference_.segment && model.valid)
  {
    // the robot's motion since the reference, in the reference's robot frame
    const double turn = std::remainder(o.rotation - reference_.rotation, 2.0 * std::numbers::pi);
    const Eigen::Vector2d step = Eigen::Rotation2Dd(-reference_.rotation) * (o.translation - reference_.translation);
    if(step.norm() > maxOdometryStep || std::fabs(turn) > maxOdometryTurn)
      ++odometryJumps_;  // not a motion between two updates: a reset or a broken counter
    else if(step.squaredNorm() > 0.0 || turn != 0.0)
    {
      const Eigen::Matrix2d r = Eigen::Rotation2Dd(-turn).toRotationMatrix();
      model.position = r * (model.position - step);
      model.velocity = r * model.velocity;
      Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
      j.topLeftCorner<2, 2>() = j.bottomRightCorner<2, 2>() = r;
      model.covariance = j * model.covariance * j.transpose();
      // odometry error: proportional to the distance walked and the angle turned
      const double st = odometryTranslationNoise * step.norm(), sr = odometryRotationNoise * std::fabs(turn);
      const Eigen::Vector2d across(-model.position.y(), model.position.x());  // d p / d theta
      model.covariance.topLeftCorner<2, 2>() += st * st * Eigen::Matrix2d::Identity() + sr * sr * across * across.transpose();
      ++odometryUpdates_;
    }
  }
  reference_ = o;
  hasReference_ = true;
}

double BallModelProvider::measurementVariance(const Eigen::Vector2d& position) const
{
  const double sigma = measurementNoiseBase + measurementNoisePerMeter * position.norm();
  return sigma * sigma;
}

void BallModelProvider::startTrack(BallModel& model, const Eigen::Vector2d& position, double variance) const
{
  model.position = position;
  model.velocity.setZero();
  model.covariance.setZero();
  model.covariance(0, 0) = model.covariance(1, 1) = variance;
  model.covariance(2, 2) = model.covariance(3, 3) = initialVelocityStd * initialVelocityStd;
}

void BallModelProvider::update(BallModel& model)
{
  const BallPerceptInput& in = theBallPerceptInput;
  model.updatedByPercept = false;
  compensateOdometry(model);  // into the robot frame of now (also sets the reference for a new track)
  if(model.valid)
    predict(model, std::min(1e-6 * static_cast<double>(in.now - model.utime), timeoutSeconds));
  model.utime = std::max(model.utime, in.now);

  const BallPercept& p = in.percept;
  if(in.hasPercept && p.seen && p.positionOnField.allFinite())
  {
    const Eigen::Vector2d z = p.positionOnField;
    const double r = measurementVariance(z);
    if(!model.valid)
    {
      startTrack(model, z, r);
      consecutiveOutliers_ = 0;
    }
    else
    {
      const Eigen::Vector2d innovation = z - model.position;
      const Eigen::Matrix2d s = model.covariance.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
      const double d2 = innovation.dot(s.ldlt().solve(innovation));
      if(d2 > gateChi2)
      {
        ++model.perceptsRejected;
        if(++consecutiveOutliers_ < resetAfterOutliers)
          return;  // keep the prediction; the percept is an outlier
        startTrack(model, z, r);  // persistent disagreement: the ball really is elsewhere
        consecutiveOutliers_ = 0;
      }
      else
      {
        consecutiveOutliers_ = 0;
        const Eigen::Matrix<double, 4, 2> k = model.covariance.leftCols<2>() * s.inverse();
        Eigen::Vector4d x;
        x << model.position, model.velocity;
        x += k * innovation;
        Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
        h(0, 0) = h(1, 1) = 1.0;
        const Eigen::Matrix4d ikh = Eigen::Matrix4d::Identity() - k * h;
        model.covariance = ikh * model.covariance * ikh.transpose() + r * k * k.transpose();  // Joseph form
        model.position = x.head<2>();
        model.velocity = x.tail<2>();
        const double speed = model.velocity.norm();
        if(speed > maxSpeed)
          model.velocity *= maxSpeed / speed;
      }
    }
    model.valid = true;
    model.lost = false;
    model.updatedByPercept = true;
    model.lastSeenUtime = p.utime > 0 ? p.utime : in.now;
    model.frameId = p.frameId;
    model.camera = p.camera;
    ++model.perceptsAccepted;
    return;
  }
  if(model.valid && 1e-6 * static_cast<double>(in.now - model.lastSeenUtime) > timeoutSeconds)
  {
    model.valid = false;
    model.lost = true;
  }
}

MAKE_MODULE(BallModelProvider)
