#include "eeball/modeling/BallModelProvider.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

void BallModelProvider::predict(BallModel& model, double dt) const
{
  if(dt <= 0)
    return;
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  const double q = accelerationNoise * accelerationNoise;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  Eigen::Matrix4d qm = Eigen::Matrix4d::Zero();
  qm(0, 0) = qm(1, 1) = q * dt3 / 3.0;
  qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = q * dt2 / 2.0;
  qm(2, 2) = qm(3, 3) = q * dt;
  Eigen::Vector4d x;
  x << model.position, model.velocity;
  x = f * x;
  model.position = x.head<2>();
  model.velocity = x.tail<2>();
  model.covariance = f * model.covariance * f.transpose() + qm;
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
