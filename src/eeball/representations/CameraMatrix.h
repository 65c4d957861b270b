#pragma once
// Pose of the camera for the current image: camera frame (x along the optical
// axis, y left, z up) to the robot's ground frame (origin on the ground below
// the torso, x forward, y left, z up), metres. See messages/image_t.lcm.
#include <string>

#include <Eigen/Geometry>

#include "eeball/representations/ImageStatus.h"

struct CameraMatrix
{
  Eigen::Isometry3d cameraToRobot = Eigen::Isometry3d::Identity();
  bool valid = false;  ///< finite, orthonormal rotation, camera above the ground
  /// Why there is no pose for an accepted image (valid false): stateMissing, stateStale or stateInvalid; none when
  /// the image itself was rejected (ImageStatus says why) or the pose is valid.
  RejectReason reason = RejectReason::none;
  std::string detail;  ///< human-readable, e.g. "newest robot state 41000 us before the image"

  /// The pose as image_t carries it: row-major camera-to-robot rotation and translation (m).
  /// Sets the transform only; checking it (and setting valid) is the caller's job.
  void setPose(const double* rotationRowMajor, const double* translation)
  {
    cameraToRobot = Eigen::Isometry3d::Identity();
    cameraToRobot.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotationRowMajor);
    cameraToRobot.translation() = Eigen::Vector3d(translation[0], translation[1], translation[2]);
  }
};
