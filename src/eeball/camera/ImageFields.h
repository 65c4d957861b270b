#pragma once
// Filling an image_t's intrinsics and pose (messages/image_t.lcm): the camera file's intrinsics
// scaled to the frame, a camera-to-ground pose as row-major rotation and translation, or none.
#include <Eigen/Geometry>

#include "eeball/camera/CameraConfig.h"
#include "spl/image_t.hpp"

namespace eeball::camera
{
/// fx, fy, cx, cy of ref scaled to m.width x m.height.
void fillIntrinsics(spl::image_t& m, const Intrinsics& ref);
/// rotation (row-major) and translation of the camera-to-ground pose.
void setPose(spl::image_t& m, const Eigen::Isometry3d& pose);
/// All zero: no pose (perception computes it from ROBOT_STATE).
void clearPose(spl::image_t& m);
} // namespace eeball::camera
