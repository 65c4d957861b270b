#include "eeball/perception/FieldColorEstimator.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "eeball/perception/ImageLines.h"

namespace eeball
{
void FieldColorEstimator::estimate(const Image& image, const geometry::CameraModel& camera, FieldColor& out)
{
  out.valid = false;
  out.samples = 0;
  out.support = 0.f;
  const int w = image.width(), h = image.height();
  if(!image.valid || !image.hasPixels())
  {
    setThresholds(out);
    return;
  }
  const int step = std::max(1, params.sampleStep);

  // 1. chroma histogram (u >> 3, v >> 3) of greenish grid samples below the horizon
  std::array<uint16_t, 32 * 32> hist{};
  int total = 0;
  // (both sample loops once per image layout: image_lines)
  image_lines::withLayout(image, [&](auto layout) {
    using Column = typename decltype(layout)::template Line<false>;
    for(int x = step / 2; x < w; x += step)
    {
      int yStart = step / 2;
      if(camera.valid)
      {
        const double top = camera.firstRowBelowHorizon(x + 0.5);
        yStart = std::max(yStart, static_cast<int>(std::ceil(top)) + step / 2);
      }
      const Column column(image, x, 0);
      for(int y = yStart; y < h; y += step)
        column.at(y, [&](int Y, int U, int V) {
          ++total;
          // green: below the neutral point in U + V (yellow-green .. blue-green, tinted light)
          if(Y < 12 || Y > 245 || U > 136 || V > 136 || (128 - U) + (128 - V) < params.minFieldChroma)
            return;
          ++hist[(U >> 3) * 32 + (V >> 3)];
        });
    }
  });
  out.samples = total;
  if(total == 0)
  {
    setThresholds(out);
    return;
  }

  // 2. peak of the 3x3-smoothed histogram; clearly green bins first (robots, walls and tinted
  //    light give large slightly-green areas), any greenish bin when those have too little support
  int best = -1, bu = 0, bv = 0;
  for(int pass = 0; pass < 2 && best < params.minSupport * total; ++pass)
  {
    best = -1;
    for(int iu = 0; iu < 32; ++iu)
      for(int iv = 0; iv < 32; ++iv)
      {
        if(pass == 0 && (128 - (iu * 8 + 4)) + (128 - (iv * 8 + 4)) < params.strongFieldChroma)
          continue;
        int s = 0;
        for(int du = -1; du <= 1; ++du)
          for(int dv = -1; dv <= 1; ++dv)
          {
            const int a = iu + du, b = iv + dv;
            if(a >= 0 && a < 32 && b >= 0 && b < 32)
              s += hist[a * 32 + b];
          }
        if(s > best)
        {
          best = s;
          bu = iu;
          bv = iv;
        }
      }
  }

  // 3. robust mean of the samples around the peak
  double sy = 0, syy = 0, su = 0, sv = 0, suu = 0, svv = 0;
  int n = 0;
  const int uLo = (bu - 1) * 8, uHi = (bu + 2) * 8, vLo = (bv - 1) * 8, vHi = (bv + 2) * 8;
  image_lines::withLayout(image, [&](auto layout) {
    using Column = typename decltype(layout)::template Line<false>;
    for(int x = step / 2; x < w; x += step)
    {
      int yStart = step / 2;
      if(camera.valid)
        yStart = std::max(yStart, static_cast<int>(std::ceil(camera.firstRowBelowHorizon(x + 0.5))) + step / 2);
      const Column column(image, x, 0);
      for(int y = yStart; y < h; y += step)
        column.at(y, [&](int Y, int U, int V) {
          if(U < uLo || U >= uHi || V < vLo || V >= vHi || Y < 12 || Y > 245)
            return;
          sy += Y;
          syy += double(Y) * Y;
          su += U;
          sv += V;
          suu += double(U) * U;
          svv += double(V) * V;
          ++n;
        });
    }
  });
  out.support = static_cast<float>(n) / total;
  if(n == 0 || out.support < params.minSupport)
  {
    setThresholds(out);
    return;
  }
  out.y = static_cast<float>(sy / n);
  out.u = static_cast<float>(su / n);
  out.v = static_cast<float>(sv / n);
  out.ySpread = static_cast<float>(std::sqrt(std::max(0.0, syy / n - (sy / n) * (sy / n))));
  const double vu = std::max(0.0, suu / n - (su / n) * (su / n)), vv = std::max(0.0, svv / n - (sv / n) * (sv / n));
  out.chromaSpread = static_cast<float>(std::sqrt(0.5 * (vu + vv)));
  out.valid = true;
  setThresholds(out);
}

void FieldColorEstimator::setThresholds(FieldColor& out) const
{
  const float fy = std::max(out.y, 1.f);
  out.whiteYMin = static_cast<int>(std::ceil(std::max(fy * params.whiteYFactor, fy + params.whiteYMinDelta)));
  out.whiteChroma2 = static_cast<int>(params.whiteChromaMax * params.whiteChromaMax);
  out.darkYMax = static_cast<int>(fy * params.darkYFactor);
  const float gx = out.u - 128.f, gy = out.v - 128.f;
  const float g = std::sqrt(gx * gx + gy * gy);
  if(!out.valid || g < 1e-3f)
  {
    out.fieldYMin = 256;  // nothing is field
    out.fieldYMax = -1;
    out.gu = out.gv = 0;
    return;
  }
  out.fieldYMin = static_cast<int>(std::floor(fy * params.fieldYMinFactor));
  out.fieldYMax = static_cast<int>(std::ceil(fy * params.fieldYMaxFactor));
  out.scaleYMin = std::max(1, std::min(static_cast<int>(0.5f * fy), out.fieldYMin));
  out.scaleYMax = std::max(out.scaleYMin, static_cast<int>(1.5f * fy));
  out.gu = static_cast<int>(std::lround(256.f * gx / g));
  out.gv = static_cast<int>(std::lround(256.f * gy / g));
  // along >= minAlong * g * (y / fy) * 256; across <= (tol + k * spread) * 256 + rel * g * (y / fy) * 256
  out.alongPerY = static_cast<int>(std::lround(256.f * params.minAlong * g / fy));
  out.acrossBase = static_cast<int>(std::lround(256.f * (params.acrossTolerance + params.acrossSpread * out.chromaSpread)));
  out.acrossPerY = static_cast<int>(std::lround(256.f * params.acrossRel * g / fy));
}

}  // namespace eeball
