#include "perception/PatchExtractor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "perception/image/YuyvConversion.h"

namespace eeball
{
void PatchExtractor::extractBox(const Image& image, int x0, int y0, int s, BallPatch& patch)
{
  patch.originX = static_cast<float>(x0);
  patch.originY = static_cast<float>(y0);
  patch.size = static_cast<float>(s);
  const int w = image.width(), h = image.height();
  box.create(s, s, CV_8UC3);
  const uint8_t fill = static_cast<uint8_t>(std::clamp(params.fillValue, 0, 255));
  // visible part of the box, widened to whole YUYV pixel pairs for the conversion
  const int ix0 = std::max(0, x0), iy0 = std::max(0, y0);
  const int ix1 = std::min(w, x0 + s), iy1 = std::min(h, y0 + s);
  if(ix1 <= ix0 || iy1 <= iy0 || image.yuyv.empty())
    box.setTo(cv::Scalar(fill, fill, fill));
  else
  {
    const bool partial = ix0 != x0 || iy0 != y0 || ix1 != x0 + s || iy1 != y0 + s;
    if(partial)
      box.setTo(cv::Scalar(fill, fill, fill));
    const int px0 = ix0 & ~1, px1 = std::min(w, (ix1 + 1) & ~1);
    yuyvToRgb(image.yuyv(cv::Rect(px0, iy0, px1 - px0, iy1 - iy0)), rgb);
    rgb(cv::Rect(ix0 - px0, 0, ix1 - ix0, iy1 - iy0)).copyTo(box(cv::Rect(ix0 - x0, iy0 - y0, ix1 - ix0, iy1 - iy0)));
  }
  cv::Mat dst(BallPatch::side, BallPatch::side, CV_8UC3, patch.rgb.data());
  if(s == BallPatch::side)
    box.copyTo(dst);
  else
    cv::resize(box, dst, dst.size(), 0, 0, s > BallPatch::side ? cv::INTER_AREA : cv::INTER_LINEAR);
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
