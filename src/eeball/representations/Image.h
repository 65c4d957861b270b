#pragma once
// The current camera image, as the camera delivers it: packed YUYV 4:2:2.
// ImageReceiver converts every accepted wire format into this layout, so
// every later module reads one format.
#include <cstdint>
#include <opencv2/core.hpp>

#include "eeball/representations/CameraInfo.h"

struct Image
{
  int64_t utime = 0;      ///< capture time, µs (from image_t)
  int64_t frameId = -1;   ///< publisher's frame counter (from image_t)
  CameraId camera = CameraId::top;
  bool valid = false;     ///< false when the current frame was rejected
  cv::Mat yuyv;           ///< CV_8UC2, height x width: Y0 U Y1 V per pixel pair; rows may be padded (use
                          ///< ptr(row) or step[0]); may point into the received message, valid for the frame

  int width() const { return yuyv.cols; }
  int height() const { return yuyv.rows; }
  /// Luminance of pixel (x, y); no bounds check.
  uint8_t y(int x, int yy) const { return yuyv.ptr<uint8_t>(yy)[2 * x]; }
  /// Chroma of the pixel pair that holds pixel (x, y); no bounds check.
  uint8_t u(int x, int yy) const { return yuyv.ptr<uint8_t>(yy)[4 * (x / 2) + 1]; }
  uint8_t v(int x, int yy) const { return yuyv.ptr<uint8_t>(yy)[4 * (x / 2) + 3]; }
};
