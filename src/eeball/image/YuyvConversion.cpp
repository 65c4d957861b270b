#include "eeball/image/YuyvConversion.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace eeball
{
namespace
{
void convert(const cv::Mat& src, cv::Mat& yuyv, int code)
{
  if(src.type() != CV_8UC3 || src.cols % 2 != 0)
    throw std::invalid_argument("rgbToYuyv: need CV_8UC3 with an even width");
  thread_local cv::Mat yuv;
  cv::cvtColor(src, yuv, code);  // full-range BT.601 YCbCr per pixel, channels Y, Cr, Cb
  yuyv.create(src.rows, src.cols, CV_8UC2);
  for(int r = 0; r < src.rows; ++r)
  {
    const uint8_t* in = yuv.ptr<uint8_t>(r);
    uint8_t* out = yuyv.ptr<uint8_t>(r);
    for(int x = 0; x < src.cols; x += 2, in += 6, out += 4)
    {
      out[0] = in[0];
      out[1] = static_cast<uint8_t>((in[2] + in[5] + 1) >> 1);  // U = Cb
      out[2] = in[3];
      out[3] = static_cast<uint8_t>((in[1] + in[4] + 1) >> 1);  // V = Cr
    }
  }
}
}  // namespace

void rgbToYuyv(const cv::Mat& rgb, cv::Mat& yuyv) { convert(rgb, yuyv, cv::COLOR_RGB2YCrCb); }
void bgrToYuyv(const cv::Mat& bgr, cv::Mat& yuyv) { convert(bgr, yuyv, cv::COLOR_BGR2YCrCb); }

void grayToYuyv(const cv::Mat& gray, cv::Mat& yuyv)
{
  if(gray.type() != CV_8UC1 || gray.cols % 2 != 0)
    throw std::invalid_argument("grayToYuyv: need CV_8UC1 with an even width");
  yuyv.create(gray.rows, gray.cols, CV_8UC2);
  for(int r = 0; r < gray.rows; ++r)
  {
    const uint8_t* in = gray.ptr<uint8_t>(r);
    uint8_t* out = yuyv.ptr<uint8_t>(r);
    for(int x = 0; x < gray.cols; ++x)
    {
      out[2 * x] = in[x];
      out[2 * x + 1] = 128;
    }
  }
}

void yuyvToYcrcb(const cv::Mat& yuyv, cv::Mat& yuv)
{
  if(yuyv.type() != CV_8UC2 || yuyv.cols % 2 != 0)
    throw std::invalid_argument("yuyvToYcrcb: need CV_8UC2 with an even width");
  yuv.create(yuyv.rows, yuyv.cols, CV_8UC3);
  for(int r = 0; r < yuyv.rows; ++r)
  {
    const uint8_t* in = yuyv.ptr<uint8_t>(r);
    uint8_t* out = yuv.ptr<uint8_t>(r);
    for(int x = 0; x < yuyv.cols; x += 2, in += 4, out += 6)
    {
      out[0] = in[0];
      out[1] = in[3];  // Cr = V
      out[2] = in[1];  // Cb = U
      out[3] = in[2];
      out[4] = in[3];
      out[5] = in[1];
    }
  }
}

void yuyvToRgb(const cv::Mat& yuyv, cv::Mat& rgb)
{
  thread_local cv::Mat ycrcb;
  yuyvToYcrcb(yuyv, ycrcb);
  cv::cvtColor(ycrcb, rgb, cv::COLOR_YCrCb2RGB);
}
}  // namespace eeball
