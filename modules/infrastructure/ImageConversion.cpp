#include "infrastructure/ImageConversion.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace infrastructure
{
void rgbToYuyv(const cv::Mat& rgb, cv::Mat& yuyv, bool bgr)
{
  if(rgb.type() != CV_8UC3 || rgb.cols % 2 != 0)
    throw std::invalid_argument("rgbToYuyv: need an 8-bit 3-channel image of even width");
  cv::Mat yuv;  // Y, Cr, Cb
  cv::cvtColor(rgb, yuv, bgr ? cv::COLOR_BGR2YCrCb : cv::COLOR_RGB2YCrCb);
  yuyv.create(rgb.rows, rgb.cols, CV_8UC2);
  for(int r = 0; r < yuv.rows; ++r)
  {
    const uint8_t* in = yuv.ptr<uint8_t>(r);
    uint8_t* out = yuyv.ptr<uint8_t>(r);
    for(int x = 0; x < yuv.cols; x += 2, in += 6, out += 4)
    {
      out[0] = in[0];
      out[1] = static_cast<uint8_t>((in[2] + in[5] + 1) >> 1);  // U = Cb
      out[2] = in[3];
      out[3] = static_cast<uint8_t>((in[1] + in[4] + 1) >> 1);  // V = Cr
    }
  }
}

void grayToYuyv(const cv::Mat& gray, cv::Mat& yuyv)
{
  if(gray.type() != CV_8UC1 || gray.cols % 2 != 0)
    throw std::invalid_argument("grayToYuyv: need an 8-bit 1-channel image of even width");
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

void yuyvToRgb(const cv::Mat& yuyv, cv::Mat& rgb, bool bgr)
{
  if(yuyv.type() != CV_8UC2 || yuyv.cols % 2 != 0)
    throw std::invalid_argument("yuyvToRgb: need packed YUYV (CV_8UC2) of even width");
  cv::Mat yuv(yuyv.rows, yuyv.cols, CV_8UC3);  // Y, Cr, Cb
  for(int r = 0; r < yuyv.rows; ++r)
  {
    const uint8_t* in = yuyv.ptr<uint8_t>(r);
    uint8_t* out = yuv.ptr<uint8_t>(r);
    for(int x = 0; x < yuyv.cols; x += 2, in += 4, out += 6)
    {
      out[0] = in[0]; out[1] = in[3]; out[2] = in[1];
      out[3] = in[2]; out[4] = in[3]; out[5] = in[1];
    }
  }
  cv::cvtColor(yuv, rgb, bgr ? cv::COLOR_YCrCb2BGR : cv::COLOR_YCrCb2RGB);
}
} // namespace infrastructure
