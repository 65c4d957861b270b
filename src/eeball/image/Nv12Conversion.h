#pragma once
// Conversions between RGB/BGR/YUYV images and NV12 4:2:0: a Y plane (height x width), then one
// plane of interleaved U V pairs at half width and half height. The same full-range BT.601
// YCbCr as image/YuyvConversion (OpenCV's COLOR_RGB2YCrCb, U = Cb, V = Cr); the chroma of a
// 2 x 2 block is the rounded-up mean of the two rows' YUYV pair chroma, ((a + b + 1) >> 1 of
// the pairs' (c + d + 1) >> 1), so an NV12 image and the YUYV image of the same pixels share
// the Y plane and every chroma value of an NV12 image is one of its YUYV image whose two rows
// agree (eeball.sim.yuv does the same). Not used: OpenCV's COLOR_YUV2RGB_NV12 (limited range).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace eeball
{
/// The two planes of one NV12 image (views when they come from one buffer).
struct Nv12Planes
{
  cv::Mat y;   ///< CV_8UC1, height x width
  cv::Mat uv;  ///< CV_8UC2, height / 2 x width / 2
};

/// rgb: CV_8UC3 (R, G, B), even width and height -> NV12 planes (allocated, contiguous).
void rgbToNv12(const cv::Mat& rgb, Nv12Planes& out);
/// bgr: CV_8UC3 (B, G, R), even width and height.
void bgrToNv12(const cv::Mat& bgr, Nv12Planes& out);
/// yuyv: CV_8UC2, even height -> NV12: the same Y plane, each block's chroma the rounded-up mean
/// of the two rows' pair chroma.
void yuyvToNv12(const cv::Mat& yuyv, Nv12Planes& out);
/// NV12 -> YUYV with each block's chroma repeated on both rows: the same value at every pixel.
void nv12ToYuyv(const Nv12Planes& in, cv::Mat& yuyv);
/// NV12 -> RGB (CV_8UC3, R G B), each block's chroma repeated, full range.
void nv12ToRgb(const Nv12Planes& in, cv::Mat& rgb);
/// One NV12 buffer (row_stride * height * 3 / 2 bytes, image_t's layout) as planes pointing into
/// it; the buffer must outlive them.
Nv12Planes nv12View(uint8_t* data, int width, int height, size_t rowStride);
/// The planes packed as image_t's FORMAT_NV12 bytes (row stride = width).
void packNv12(const Nv12Planes& in, std::vector<uint8_t>& bytes);
}  // namespace eeball
