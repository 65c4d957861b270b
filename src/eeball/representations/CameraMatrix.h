#pragma once
// Pose of the camera for the current image: camera frame (x along the optical
// axis, y left, z up) to the robot's ground frame (origin on the ground below
// the torso, x forward, y left, z up), metres. See messages/image_t.lcm.
#include <Eigen/Geometry>

struct CameraMatrix
{
  Eigen::Isometry3d cameraToRobot = Eigen::Isometry3d::Identity();
  bool valid = false;  ///< finite, orthonormal rotation, camera above the ground

  /// The pose as image_t carries it: row-major camera-to-robot rotation and translation (m).
  /// Sets the transform only; checking it (and setting valid) is the caller's job.
  void setPose(const double* rotationRowMajor, const double* translation)
  {
    cameraToRobot = Eigen::Isometry3d::Identity();
    cameraToRobot.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotationRowMajor);
    cameraToRobot.translation() = Eigen::Vector3d(translation[0], translation[1], translation[2]);
  }
};
