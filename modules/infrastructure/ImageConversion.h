#pragma once
// Colour conversions between the camera's packed YUYV and RGB/BGR/grey. The NAO
// camera's YUV is full-range BT.601 YCbCr as in JPEG/JFIF (U = Cb, V = Cr):
//   Y = 0.299 R + 0.587 G + 0.114 B, U = 128 + 0.564 (B - Y), V = 128 + 0.713 (R - Y)
// which is OpenCV's COLOR_RGB2YCrCb (channel order Y, Cr, Cb). Not used:
// OpenCV's COLOR_RGB2YUV (analogue-YUV coefficients 0.492/0.877) and its YUYV
// conversions (limited range 16..235). Chroma of a pixel pair is the mean of both.
#include <opencv2/core.hpp>

namespace infrastructure
{
/// 3-channel 8-bit image (RGB when bgr is false) to packed YUYV (CV_8UC2); width must be even.
void rgbToYuyv(const cv::Mat& rgb, cv::Mat& yuyv, bool bgr = false);
/// 1-channel 8-bit grey to YUYV with neutral chroma.
void grayToYuyv(const cv::Mat& gray, cv::Mat& yuyv);
/// Packed YUYV (CV_8UC2) to 3-channel RGB (or BGR), full range.
void yuyvToRgb(const cv::Mat& yuyv, cv::Mat& rgb, bool bgr = false);
} // namespace infrastructure
