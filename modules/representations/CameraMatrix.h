#pragma once
// Pose of the camera for the current image: camera frame (x along the optical
// axis, y left, z up) to the robot's ground frame (origin on the ground below
// the torso, x forward, y left, z up), metres. See messages/image_t.lcm.
#include <Eigen/Geometry>

struct CameraMatrix
{
  Eigen::Isometry3d cameraToRobot = Eigen::Isometry3d::Identity();
  bool valid = false;  ///< finite, orthonormal rotation, camera above the ground
};
