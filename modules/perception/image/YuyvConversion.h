#pragma once
// Conversions between RGB/BGR images and packed YUYV 4:2:2 (Y0 U Y1 V), with
// BT.601 full-range YUV exactly as OpenCV's COLOR_RGB2YUV / COLOR_YUV2RGB_YUYV:
// the chroma of a pixel pair is the mean of the two pixels' chroma (rounded).
// One implementation, used by extract_candidates, the tests and ImageReceiver.
#include <opencv2/core.hpp>

namespace eeball
{
/// rgb: CV_8UC3 (R, G, B), even width. yuyv: resized to CV_8UC2, same size.
void rgbToYuyv(const cv::Mat& rgb, cv::Mat& yuyv);
/// bgr: CV_8UC3 (B, G, R), even width.
void bgrToYuyv(const cv::Mat& bgr, cv::Mat& yuyv);
/// yuyv: CV_8UC2 -> rgb CV_8UC3 (R, G, B).
void yuyvToRgb(const cv::Mat& yuyv, cv::Mat& rgb);
}  // namespace eeball
