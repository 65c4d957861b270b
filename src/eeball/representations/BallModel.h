#pragma once
// The filtered ball on the ground, robot-relative, with its uncertainty.
#include <Eigen/Core>
#include <cstdint>

#include "eeball/representations/CameraInfo.h"

struct BallModel
{
  int64_t utime = 0;               ///< time of this estimate, µs
  int64_t frameId = -1;            ///< frame of the last percept that updated it
  CameraId camera = CameraId::top;
  bool valid = false;              ///< false before the first percept and after the timeout
  bool lost = false;               ///< true once the timeout has fired
  Eigen::Vector2d position = Eigen::Vector2d::Zero();   ///< metres
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();   ///< m/s
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();  ///< over (x, y, vx, vy)
  int64_t lastSeenUtime = 0;       ///< 0: never
  int perceptsAccepted = 0;
  int perceptsRejected = 0;        ///< outliers removed by gating
  bool updatedByPercept = false;   ///< this update used a percept (vs. prediction only)
};
