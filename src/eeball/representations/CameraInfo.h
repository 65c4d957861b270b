#pragma once
// Intrinsics of the camera that took the current image.
#include <cstdint>

enum class CameraId : int8_t { top = 0, bottom = 1 };

inline const char* cameraName(CameraId c) { return c == CameraId::top ? "top" : "bottom"; }

struct CameraInfo
{
  CameraId camera = CameraId::top;
  int width = 640;     ///< pixels
  int height = 480;    ///< pixels
  double fx = 0.0;     ///< focal lengths, pixels
  double fy = 0.0;
  double cx = 0.0;     ///< principal point, pixels
  double cy = 0.0;
  bool valid = false;
};
