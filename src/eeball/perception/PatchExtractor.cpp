#include "eeball/perception/PatchExtractor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>


namespace eeball
{
void PatchExtractor::extractBox(const Image& image, int x0, int y0, int s, BallPatch& patch)
{
  patch.originX = static_cast<float>(x0);
  patch.originY = static_cast<float>(y0);
  patch.size = static_cast<float>(s);
  const int w = image.width(), h = image.height();
  const uint8_t fill = static_cast<uint8_t>(std::clamp(params.fillValue, 0, 255));
  // The box is sampled at n x n points (pixel nearest to each cell centre): n = s below 32 px
  // (then enlarged bilinearly), else n = 32 * m with m = min(4, s / 32) (then averaged m x m,
  // an exact integer area reduction). YUV is resampled and converted to RGB at 32 x 32 (the
  // full-range BT.601 conversion is affine, so averaging commutes with it up to rounding).
  const int m = std::clamp(s / BallPatch::side, 1, 4);
  const int n = s < BallPatch::side ? s : BallPatch::side * m;
  const double cell = static_cast<double>(s) / n;
  // reused buffer (n <= 128): no allocation per patch
  if(boxBuffer.size() < static_cast<size_t>(n) * n * 3)
    boxBuffer.resize(static_cast<size_t>(BallPatch::side * 4) * BallPatch::side * 4 * 3);
  cv::Mat box(n, n, CV_8UC3, boxBuffer.data());
  const bool haveImage = !image.yuyv.empty() && image.yuyv.type() == CV_8UC2;
  xs.resize(n);
  for(int i = 0; i < n; ++i)
    xs[i] = x0 + static_cast<int>(std::floor((i + 0.5) * cell));
  for(int j = 0; j < n; ++j)
  {
    uint8_t* out = box.ptr<uint8_t>(j);
    const int iy = y0 + static_cast<int>(std::floor((j + 0.5) * cell));
    if(!haveImage || iy < 0 || iy >= h)
    {
      for(int i = 0; i < n; ++i, out += 3)
      {
        out[0] = fill;
        out[1] = 128;
        out[2] = 128;
      }
      continue;
    }
    const uint8_t* row = image.yuyv.ptr<uint8_t>(iy);
    for(int i = 0; i < n; ++i, out += 3)
    {
      const int ix = xs[i];
      if(ix < 0 || ix >= w)
      {
        out[0] = fill;
        out[1] = 128;
        out[2] = 128;
      }
      else
      {
        const uint8_t* pair = row + 4 * (ix >> 1);
        out[0] = pair[(ix & 1) << 1];
        out[1] = pair[3];  // Y, Cr (= V), Cb (= U): OpenCV's YCrCb order
        out[2] = pair[1];
      }
    }
  }
  cv::Mat dst(BallPatch::side, BallPatch::side, CV_8UC3, patch.rgb.data());
  if(n == BallPatch::side)
    cv::cvtColor(box, dst, cv::COLOR_YCrCb2RGB);
  else
  {
    cv::resize(box, yuv32, cv::Size(BallPatch::side, BallPatch::side), 0, 0,
               n > BallPatch::side ? cv::INTER_AREA : cv::INTER_LINEAR);
    cv::cvtColor(yuv32, dst, cv::COLOR_YCrCb2RGB);
  }
}

void PatchExtractor::extract(const Image& image, const BallCandidates& candidates, BallPatches& out)
{
  out.patches.resize(candidates.candidates.size());
  for(size_t i = 0; i < candidates.candidates.size(); ++i)
  {
    const BallCandidate& c = candidates.candidates[i];
    const float side = 2.f * params.patchScale * (std::isfinite(c.radius) ? c.radius : 0.f);
    const int s = std::clamp(static_cast<int>(std::lround(side)), std::max(2, params.minBoxSize), 4096);
    const int x0 = static_cast<int>(std::lround(c.x - 0.5f * s));
    const int y0 = static_cast<int>(std::lround(c.y - 0.5f * s));
    extractBox(image, x0, y0, s, out.patches[i]);
    out.patches[i].candidateIndex = static_cast<int>(i);
  }
}
}  // namespace eeball
