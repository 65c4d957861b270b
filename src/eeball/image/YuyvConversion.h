#pragma once
// Conversions between RGB/BGR/grey images and packed YUYV 4:2:2 (Y0 U Y1 V).
// The NAO camera's YUV is full-range BT.601 YCbCr as in JPEG/JFIF, U = Cb, V = Cr:
//   Y = 0.299 R + 0.587 G + 0.114 B, U = 128 + 0.564 (B - Y), V = 128 + 0.713 (R - Y)
// i.e. OpenCV's COLOR_RGB2YCrCb (channel order Y, Cr, Cb), as the simulator
// (eeball.sim.yuv). The chroma of a pixel pair is the mean of the two pixels'
// chroma (rounded up at .5); decoding repeats the pair's chroma. Not used:
// OpenCV's COLOR_RGB2YUV (analogue-YUV scaling 0.492/0.877) and its YUYV
// conversions (limited range 16..235). One implementation, used by ImageReceiver,
// the patch extraction, extract_candidates and the tests.
#include <opencv2/core.hpp>

namespace eeball
{
/// rgb: CV_8UC3 (R, G, B), even width. yuyv: resized to CV_8UC2, same size.
void rgbToYuyv(const cv::Mat& rgb, cv::Mat& yuyv);
/// bgr: CV_8UC3 (B, G, R), even width.
void bgrToYuyv(const cv::Mat& bgr, cv::Mat& yuyv);
/// yuyv: CV_8UC2 (may be a ROI starting at an even column) -> rgb CV_8UC3 (R, G, B), full range.
void yuyvToRgb(const cv::Mat& yuyv, cv::Mat& rgb);
/// gray: CV_8UC1, even width -> YUYV with neutral chroma.
void grayToYuyv(const cv::Mat& gray, cv::Mat& yuyv);
/// yuyv: CV_8UC2 -> ycrcb CV_8UC3 (Y, Cr, Cb per pixel, the pair's chroma repeated; OpenCV's order).
void yuyvToYcrcb(const cv::Mat& yuyv, cv::Mat& ycrcb);
}  // namespace eeball
