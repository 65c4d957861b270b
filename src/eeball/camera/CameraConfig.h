#pragma once
// A camera's file (config/camera/top.toml, config/camera/bottom.toml): the intrinsics at a
// reference resolution, scaled to the size a frame has, and the V4L2 device settings and controls.
// Errors are eeball::framework::ConfigError with file and line (exit code 2 in the camera process).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "eeball/camera/V4l2Capture.h"

namespace eeball::camera
{
struct Intrinsics
{
  int width = 640, height = 480;  ///< the resolution fx..cy belong to
  double fx = 0, fy = 0, cx = 0, cy = 0;
  /// The same camera at another resolution (the sensor's field of view is the same at 640x480 and
  /// 1280x960): focal lengths and principal point scale with the size (pixel edges at integers,
  /// messages/image_t.lcm, so no half-pixel shift).
  Intrinsics scaledTo(int w, int h) const;
};

/// Intrinsics of a pinhole camera with the given opening angles (degrees), principal point in the centre.
Intrinsics fromOpeningAngles(int width, int height, double horizontalDeg, double verticalDeg);

struct CameraConfig
{
  std::string file;
  Intrinsics intrinsics;
  V4l2Settings device;   ///< [device] and [controls]
};

/// Reads the file; [controls] keys are applied with every "*auto*" control first (an exposure or
/// white balance takes effect only once its automatic mode is off), the rest in name order.
CameraConfig loadCameraConfig(const std::string& path);
} // namespace eeball::camera
