#include "eeball/modeling/BallModelProvider.h"

#include "eeball/modeling/BallMotion.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

void BallModelProvider::predict(BallModel& model, double dt) const
{
  eeball::modeling::propagateBall(model.position, model.velocity, model.covariance, dt, rollingFriction,
                                  accelerationNoise);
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
      eeball::modeling::applyRobotMotion(model.position, model.velocity, model.covariance, step, turn,
                                         odometryTranslationNoise, odometryRotationNoise);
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
