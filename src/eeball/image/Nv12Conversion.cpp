#include "eeball/image/Nv12Conversion.h"

#include <cstring>
#include <stdexcept>
#include <vector>

#include "eeball/image/YuyvConversion.h"

namespace eeball
{
void yuyvToNv12(const cv::Mat& yuyv, Nv12Planes& out)
{
  if(yuyv.type() != CV_8UC2 || yuyv.cols % 2 != 0 || yuyv.rows % 2 != 0)
    throw std::invalid_argument("yuyvToNv12: need CV_8UC2 with an even width and height");
  out.y.create(yuyv.rows, yuyv.cols, CV_8UC1);
  out.uv.create(yuyv.rows / 2, yuyv.cols / 2, CV_8UC2);
  for(int r = 0; r < yuyv.rows; r += 2)
  {
    const uint8_t* a = yuyv.ptr<uint8_t>(r);
    const uint8_t* b = yuyv.ptr<uint8_t>(r + 1);
    uint8_t* ya = out.y.ptr<uint8_t>(r);
    uint8_t* yb = out.y.ptr<uint8_t>(r + 1);
    uint8_t* uv = out.uv.ptr<uint8_t>(r / 2);
    for(int x = 0; x < yuyv.cols; x += 2, a += 4, b += 4, uv += 2)
    {
      ya[x] = a[0], ya[x + 1] = a[2];
      yb[x] = b[0], yb[x + 1] = b[2];
      uv[0] = static_cast<uint8_t>((a[1] + b[1] + 1) >> 1);  // U = Cb
      uv[1] = static_cast<uint8_t>((a[3] + b[3] + 1) >> 1);  // V = Cr
    }
  }
}

void rgbToNv12(const cv::Mat& rgb, Nv12Planes& out)
{
  thread_local cv::Mat yuyv;
  rgbToYuyv(rgb, yuyv);
  yuyvToNv12(yuyv, out);
}

void bgrToNv12(const cv::Mat& bgr, Nv12Planes& out)
{
  thread_local cv::Mat yuyv;
  bgrToYuyv(bgr, yuyv);
  yuyvToNv12(yuyv, out);
}

void nv12ToYuyv(const Nv12Planes& in, cv::Mat& yuyv)
{
  if(in.y.type() != CV_8UC1 || in.uv.type() != CV_8UC2 || in.y.cols % 2 != 0 || in.y.rows % 2 != 0 ||
     in.uv.cols != in.y.cols / 2 || in.uv.rows != in.y.rows / 2)
    throw std::invalid_argument("nv12ToYuyv: need a CV_8UC1 Y plane of even size and a CV_8UC2 half-size UV plane");
  yuyv.create(in.y.rows, in.y.cols, CV_8UC2);
  for(int r = 0; r < in.y.rows; ++r)
  {
    const uint8_t* y = in.y.ptr<uint8_t>(r);
    const uint8_t* uv = in.uv.ptr<uint8_t>(r / 2);
    uint8_t* o = yuyv.ptr<uint8_t>(r);
    for(int x = 0; x < in.y.cols; x += 2, uv += 2, o += 4)
    {
      o[0] = y[x];
      o[1] = uv[0];
      o[2] = y[x + 1];
      o[3] = uv[1];
    }
  }
}

void nv12ToRgb(const Nv12Planes& in, cv::Mat& rgb)
{
  thread_local cv::Mat yuyv;
  nv12ToYuyv(in, yuyv);
  yuyvToRgb(yuyv, rgb);
}

Nv12Planes nv12View(uint8_t* data, int width, int height, size_t rowStride)
{
  Nv12Planes p;
  p.y = cv::Mat(height, width, CV_8UC1, data, rowStride);
  p.uv = cv::Mat(height / 2, width / 2, CV_8UC2, data + rowStride * static_cast<size_t>(height), rowStride);
  return p;
}

void packNv12(const Nv12Planes& in, std::vector<uint8_t>& bytes)
{
  const int w = in.y.cols, h = in.y.rows;
  bytes.resize(static_cast<size_t>(w) * h * 3 / 2);
  for(int r = 0; r < h; ++r)
    std::memcpy(bytes.data() + static_cast<size_t>(r) * w, in.y.ptr<uint8_t>(r), static_cast<size_t>(w));
  for(int r = 0; r < h / 2; ++r)
    std::memcpy(bytes.data() + static_cast<size_t>(w) * (h + r), in.uv.ptr<uint8_t>(r), static_cast<size_t>(w));
}
}  // namespace eeball
