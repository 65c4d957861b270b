#include "eeball/perception/BallPredictionProvider.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "eeball/kinematics/RobotStateBuffer.h"
#include "eeball/modeling/BallMotion.h"
#include "eeball/perception/geometry/CameraGeometry.h"

void BallPredictionProvider::update(BallPrediction& prediction)
{
  prediction = BallPrediction{};
  const BallModel& m = theIncomingBallModel.model;
  if(!enabled || !m.valid || !theImage.valid || m.lastSeenUtime <= 0)
    return;
  eeball::geometry::CameraModel camera;
  if(!camera.set(theCameraInfo, theCameraMatrix))
    return;
  const int64_t t = theImage.utime;
  const int64_t unseen = t - m.lastSeenUtime;
  if(static_cast<double>(unseen) > 1000.0 * maxUnseenMs || static_cast<double>(t - m.utime) > 1000.0 * maxModelAgeMs)
    return;
  if(!m.position.allFinite() || !m.velocity.allFinite() || !m.covariance.allFinite())
    return;

  // the model at the image's capture time, in the robot frame of that time
  Eigen::Vector2d p = m.position, v = m.velocity;
  Eigen::Matrix4d cov = m.covariance;
  eeball::modeling::propagateBall(p, v, cov, 1e-6 * static_cast<double>(t - m.utime), rollingFriction,
                                  accelerationNoise);
  if(t != m.utime && !theRobotStates.states.empty())
  {
    using Buffer = eeball::kinematics::RobotStateBuffer;
    eeball::kinematics::RobotState then, now;
    if(Buffer::at(theRobotStates.states, m.utime, odometryMaxAgeUs, then) == Buffer::Result::ok &&
       Buffer::at(theRobotStates.states, t, odometryMaxAgeUs, now) == Buffer::Result::ok)
    {
      const double turn = std::remainder(now.odometry.z() - then.odometry.z(), 2.0 * std::numbers::pi);
      const Eigen::Vector2d step = Eigen::Rotation2Dd(-then.odometry.z()) * (now.odometry.head<2>() - then.odometry.head<2>());
      eeball::modeling::applyRobotMotion(p, v, cov, step, turn, odometryTranslationNoise, odometryRotationNoise);
    }
  }

  // into this image: centre, radius, and the position covariance through the projection's Jacobian
  const Eigen::Vector3d centre(p.x(), p.y(), ballRadius);
  const auto uv = camera.robotToImage(centre);
  if(!uv || !uv->allFinite() || uv->x() < 0 || uv->y() < 0 || uv->x() >= camera.width || uv->y() >= camera.height)
    return;
  const auto radius = camera.sphereRadiusInImage(centre, ballRadius);
  constexpr double h = 0.01;  // m
  const auto ux = camera.robotToImage(centre + Eigen::Vector3d(h, 0, 0));
  const auto uy = camera.robotToImage(centre + Eigen::Vector3d(0, h, 0));
  if(!radius || !ux || !uy)
    return;
  Eigen::Matrix2d j;
  j.col(0) = (*ux - *uv) / h;
  j.col(1) = (*uy - *uv) / h;
  const Eigen::Matrix2d s = j * cov.topLeftCorner<2, 2>() * j.transpose();
  const double largest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(s, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  const double sigma = std::max(minSigmaPx, std::sqrt(std::max(0.0, largest)));
  if(!std::isfinite(sigma))
    return;

  prediction.valid = true;
  prediction.x = static_cast<float>(uv->x());
  prediction.y = static_cast<float>(uv->y());
  prediction.radius = static_cast<float>(*radius);
  prediction.sigma = static_cast<float>(sigma);
  prediction.gate = static_cast<float>(gateSigmas * sigma);
  prediction.distance = static_cast<float>(p.norm());
  prediction.ageUs = unseen;

  // evidence: only accepts at the plain threshold confirm the ball, and their weight decays
  const BallEvidence& e = theIncomingBallModel.evidence;
  const int64_t newest = e.newestAtOrBefore(t);
  if(newest <= 0 || sigma > maxWeightSigmaPx)
    return;
  const int64_t window = static_cast<int64_t>(1000.0 * confirmWindowMs);
  if(e.countIn(newest - window, newest) < minIndependentAccepts)
    return;
  const double since = 1e-3 * static_cast<double>(t - newest);  // ms
  prediction.weight = static_cast<float>(std::clamp(1.0 - since / evidenceDecayMs, 0.0, 1.0));
}

MAKE_MODULE(BallPredictionProvider)
