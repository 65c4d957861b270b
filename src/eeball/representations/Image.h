#pragma once
// The current camera image in one of the two layouts cameras deliver: packed YUYV 4:2:2 (the
// NAO) or NV12 4:2:0 (a Y plane and an interleaved U V plane at half width and height, the
// Booster K1's Jetson camera). ImageReceiver keeps either as the message's bytes and converts
// every other wire format into YUYV, so every later module reads one of these two layouts.
#include <cstdint>
#include <opencv2/core.hpp>

#include "eeball/representations/CameraInfo.h"

enum class PixelLayout : uint8_t
{
  yuyv,  ///< Image::yuyv holds the pixels
  nv12   ///< Image::nv12Y and Image::nv12UV hold them
};

struct Image
{
  int64_t utime = 0;      ///< capture time, µs (from image_t)
  int64_t frameId = -1;   ///< publisher's frame counter (from image_t)
  CameraId camera = CameraId::top;
  bool valid = false;     ///< false when the current frame was rejected
  PixelLayout layout = PixelLayout::yuyv;
  cv::Mat yuyv;           ///< CV_8UC2, height x width: Y0 U Y1 V per pixel pair; rows may be padded (use
                          ///< ptr(row) or step[0]); may point into the received message, valid for the frame
  cv::Mat nv12Y;          ///< NV12: CV_8UC1, height x width, the luminance plane (rows may be padded)
  cv::Mat nv12UV;         ///< NV12: CV_8UC2, height / 2 x width / 2: U V of each 2 x 2 pixel block

  bool isNv12() const { return layout == PixelLayout::nv12; }
  int width() const { return isNv12() ? nv12Y.cols : yuyv.cols; }
  int height() const { return isNv12() ? nv12Y.rows : yuyv.rows; }
  /// Pixels of a consistent layout are present (the YUYV matrix, or both NV12 planes of matching sizes).
  bool hasPixels() const
  {
    if(!isNv12())
      return !yuyv.empty() && yuyv.type() == CV_8UC2;
    return !nv12Y.empty() && nv12Y.type() == CV_8UC1 && nv12UV.type() == CV_8UC2 && nv12Y.cols % 2 == 0 &&
           nv12Y.rows % 2 == 0 && nv12UV.cols == nv12Y.cols / 2 && nv12UV.rows == nv12Y.rows / 2;
  }
  /// Makes the image YUYV (the NV12 planes released).
  void setYuyv(const cv::Mat& packed)
  {
    layout = PixelLayout::yuyv;
    yuyv = packed;
    nv12Y.release();
    nv12UV.release();
  }
  /// Makes the image NV12 (the YUYV matrix released).
  void setNv12(const cv::Mat& y, const cv::Mat& uv)
  {
    layout = PixelLayout::nv12;
    nv12Y = y;
    nv12UV = uv;
    yuyv.release();
  }
  void releasePixels()
  {
    yuyv.release();
    nv12Y.release();
    nv12UV.release();
  }
  /// Luminance of pixel (x, y); no bounds check.
  uint8_t y(int x, int yy) const { return isNv12() ? nv12Y.ptr<uint8_t>(yy)[x] : yuyv.ptr<uint8_t>(yy)[2 * x]; }
  /// Chroma of pixel (x, y) (of its YUYV pixel pair, or of its NV12 2 x 2 block); no bounds check.
  uint8_t u(int x, int yy) const
  {
    return isNv12() ? nv12UV.ptr<uint8_t>(yy / 2)[2 * (x / 2)] : yuyv.ptr<uint8_t>(yy)[4 * (x / 2) + 1];
  }
  uint8_t v(int x, int yy) const
  {
    return isNv12() ? nv12UV.ptr<uint8_t>(yy / 2)[2 * (x / 2) + 1] : yuyv.ptr<uint8_t>(yy)[4 * (x / 2) + 3];
  }
};
