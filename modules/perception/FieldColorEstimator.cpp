#include "perception/FieldColorEstimator.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace eeball
{
void FieldColorEstimator::estimate(const Image& image, const geometry::CameraModel& camera, FieldColor& out)
{
  out.valid = false;
  out.samples = 0;
  out.support = 0.f;
  const int w = image.width(), h = image.height();
  if(!image.valid || image.yuyv.empty() || image.yuyv.type() != CV_8UC2)
  {
    out.lut.fill(static_cast<uint8_t>(ColorClass::other));
    lutValid = false;
    return;
  }
  const int step = std::max(1, params.sampleStep);

  // 1. chroma histogram (u >> 3, v >> 3) of greenish grid samples below the horizon
  std::array<uint16_t, 32 * 32> hist{};
  int total = 0;
  for(int x = step / 2; x < w; x += step)
  {
    int yStart = step / 2;
    if(camera.valid)
    {
      const double top = camera.firstRowBelowHorizon(x + 0.5);
      yStart = std::max(yStart, static_cast<int>(std::ceil(top)) + step / 2);
    }
    for(int y = yStart; y < h; y += step)
    {
      const uint8_t* p = image.yuyv.ptr<uint8_t>(y) + 4 * (x / 2);
      const int Y = p[(x & 1) * 2], U = p[1], V = p[3];
      ++total;
      if(Y < 12 || Y > 245 || U > 140 || V > 140)
        continue;
      const float cu = U - 128.f, cv = V - 128.f;
      if(cu * cu + cv * cv < params.minFieldChroma * params.minFieldChroma)
        continue;
      ++hist[(U >> 3) * 32 + (V >> 3)];
    }
  }
  out.samples = total;
  if(total == 0)
  {
    out.lut.fill(static_cast<uint8_t>(ColorClass::other));
    lutValid = false;
    return;
  }

  // 2. peak of the 3x3-smoothed histogram
  int best = -1, bu = 0, bv = 0;
  for(int iu = 0; iu < 32; ++iu)
    for(int iv = 0; iv < 32; ++iv)
    {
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

  // 3. robust mean of the samples around the peak
  double sy = 0, syy = 0, su = 0, sv = 0;
  int n = 0;
  const int uLo = (bu - 1) * 8, uHi = (bu + 2) * 8, vLo = (bv - 1) * 8, vHi = (bv + 2) * 8;
  for(int x = step / 2; x < w; x += step)
  {
    int yStart = step / 2;
    if(camera.valid)
      yStart = std::max(yStart, static_cast<int>(std::ceil(camera.firstRowBelowHorizon(x + 0.5))) + step / 2);
    for(int y = yStart; y < h; y += step)
    {
      const uint8_t* p = image.yuyv.ptr<uint8_t>(y) + 4 * (x / 2);
      const int Y = p[(x & 1) * 2], U = p[1], V = p[3];
      if(U < uLo || U >= uHi || V < vLo || V >= vHi || Y < 12 || Y > 245)
        continue;
      sy += Y;
      syy += double(Y) * Y;
      su += U;
      sv += V;
      ++n;
    }
  }
  out.support = static_cast<float>(n) / total;
  if(n == 0 || out.support < params.minSupport)
  {
    out.lut.fill(static_cast<uint8_t>(ColorClass::other));
    lutValid = false;
    return;
  }
  out.y = static_cast<float>(sy / n);
  out.u = static_cast<float>(su / n);
  out.v = static_cast<float>(sv / n);
  out.ySpread = static_cast<float>(std::sqrt(std::max(0.0, syy / n - (sy / n) * (sy / n))));
  out.valid = true;

  // 4. lookup table, rebuilt only when the colour moved noticeably
  if(!lutValid || std::abs(out.y - lutY) > 1.f || std::abs(out.u - lutU) > 0.5f || std::abs(out.v - lutV) > 0.5f)
  {
    buildLut(out);
    cached = out.lut;
    lutY = out.y;
    lutU = out.u;
    lutV = out.v;
    lutValid = true;
  }
  else
    out.lut = cached;
}

void FieldColorEstimator::buildLut(FieldColor& out) const
{
  const float fy = std::max(out.y, 1.f);
  const float gu = out.u - 128.f, gv = out.v - 128.f;
  const float g = std::sqrt(gu * gu + gv * gv);
  const float tol = params.fieldChromaTolerance + params.fieldChromaToleranceRel * g;
  const float yMin = std::min(fy * params.fieldYMinFactor, fy - 3.f * out.ySpread);
  const float yMax = std::max(fy * params.fieldYMaxFactor, fy + 3.f * out.ySpread);
  const float whiteY = std::max(fy * params.whiteYFactor, fy + params.whiteYMinDelta);
  const float darkY = fy * params.darkYFactor;
  const int ys = 8 - FieldColor::yBits, us = 8 - FieldColor::uBits, vs = 8 - FieldColor::vBits;
  for(int iy = 0; iy < (1 << FieldColor::yBits); ++iy)
  {
    const float Y = (iy << ys) + (1 << ys) * 0.5f;
    const float scale = Y / fy;
    for(int iu = 0; iu < (1 << FieldColor::uBits); ++iu)
    {
      const float cu = (iu << us) + (1 << us) * 0.5f - 128.f;
      for(int iv = 0; iv < (1 << FieldColor::vBits); ++iv)
      {
        const float cv = (iv << vs) + (1 << vs) * 0.5f - 128.f;
        ColorClass c;
        const float du = cu - gu * std::min(scale, 1.5f), dv = cv - gv * std::min(scale, 1.5f);
        const float chroma = std::sqrt(cu * cu + cv * cv);
        if(out.valid && Y >= yMin && Y <= yMax && std::sqrt(du * du + dv * dv) <= tol * std::max(0.5f, std::min(scale, 1.5f)) &&
           // must still look greenish: on the field side of the neutral axis
           (cu * gu + cv * gv) > 0.3f * chroma * g)
          c = ColorClass::field;
        else if(Y >= whiteY && chroma <= params.whiteChromaMax)
          c = ColorClass::white;
        else if(Y <= darkY)
          c = ColorClass::dark;
        else if(chroma <= params.whiteChromaMax * 0.6f && Y > fy)
          c = ColorClass::white;  // greyish and brighter than the field (shaded white)
        else
          c = ColorClass::other;
        out.lut[(iy << (FieldColor::uBits + FieldColor::vBits)) | (iu << FieldColor::vBits) | iv] = static_cast<uint8_t>(c);
      }
    }
  }
}
}  // namespace eeball
