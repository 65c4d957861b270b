#pragma once
// Conversions between RGB/BGR images and packed YUYV 4:2:2 (Y0 U Y1 V), with
// BT.601 full-range ("JPEG") YUV as OpenCV's COLOR_RGB2YUV / COLOR_YUV2RGB and
// the simulator (scripts/sim/yuv.py): the chroma of a pixel pair is the mean of
// the two pixels' chroma (rounded up at .5); decoding repeats the pair's chroma.
// NOTE: OpenCV's COLOR_YUV2RGB_YUYV is limited range (Y 16..235) and is not
// used. One implementation, used by extract_candidates, the patch extraction,
// the tests and ImageReceiver.
#include <opencv2/core.hpp>

namespace eeball
{
/// rgb: CV_8UC3 (R, G, B), even width. yuyv: resized to CV_8UC2, same size.
void rgbToYuyv(const cv::Mat& rgb, cv::Mat& yuyv);
/// bgr: CV_8UC3 (B, G, R), even width.
void bgrToYuyv(const cv::Mat& bgr, cv::Mat& yuyv);
/// yuyv: CV_8UC2 (may be a ROI starting at an even column) -> rgb CV_8UC3 (R, G, B), full range.
void yuyvToRgb(const cv::Mat& yuyv, cv::Mat& rgb);
/// yuyv: CV_8UC2 -> yuv CV_8UC3 (Y, U, V per pixel, the pair's chroma repeated).
void yuyvToYuv(const cv::Mat& yuyv, cv::Mat& yuv);
}  // namespace eeball
