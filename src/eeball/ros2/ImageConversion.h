#pragma once
// From a ROS 2 image, its camera info and its camera pose to the image_t perception reads.
// The pixels are copied once, from the received DDS sample straight into the encoded LCM
// message (encodeImageMessage); NV12 is converted to YUYV on the way where image_t has no
// NV12 format. Every check that fails names its reason (counted by the bridge).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "eeball/ros2/RosMessages.h"
#include "spl/image_t.hpp"

namespace eeball::ros2
{
/// image_t's format for a ROS encoding (yuv422_yuy2, yuyv, nv12, rgb8, bgr8, mono8), or none
std::optional<int8_t> formatOfEncoding(const std::string& encoding);
/// true when this build's image_t carries NV12 as it is (FORMAT_NV12); false: converted to YUYV
bool imageHasNv12();

struct Intrinsics
{
  double fx = 0, fy = 0, cx = 0, cy = 0;
  uint32_t width = 0, height = 0;  ///< the size they belong to
};

/// The intrinsics of a CameraInfo (k), checked: finite, positive focal lengths, a size.
/// warning: filled when the distortion is not none/plumb_bob with zero coefficients (the image is
/// used as if it were undistorted).
std::optional<Intrinsics> intrinsicsOf(const CameraInfoMsg& info, std::string& error, std::string& warning);

/// The optical frame (REP 103: z forward, x right, y down) to image_t's camera frame (x forward,
/// y left, z up): groundFromCamera = groundFromOptical * opticalFromCamera()
const Eigen::Matrix3d& opticalFromCamera();

/// Checks an image's geometry against its encoding: a reason ("bad_dimensions", "size_mismatch",
/// "unknown_encoding") with detail, or empty when it is usable.
std::string checkImage(const ImageMsg& m, uint32_t maxWidth, uint32_t maxHeight, std::string& detail);

/// The encoded image_t (LCM bytes, fingerprint first) of an image that passed checkImage, with
/// intrinsics scaled to its size and the camera-to-ground pose. `fields` gives utime, frame_id
/// and camera; out is reused between frames (no allocation once it is large enough).
void encodeImageMessage(const ImageMsg& m, const Intrinsics& k, const Eigen::Isometry3d& groundFromCamera,
                        spl::image_t fields, std::vector<uint8_t>& out);
}  // namespace eeball::ros2
