#pragma once
// Per-frame estimate of the field (carpet) colour and the colour classes that
// the scan lines use; FieldColorProvider fills it from the YUYV image.
//
// Lighting changes scale luminance and chroma together, so a field pixel's
// chroma c = (u - 128, v - 128) is compared with the field chroma g scaled by
// the pixel's luminance ratio s = y / fieldY (clamped to 0.5 .. 1.5): its
// component along g must be at least minAlong * |g| * s, its distance from
// the line through g at most maxAcross. Integer arithmetic, no table.
#include <algorithm>
#include <cstdint>

enum class ColorClass : uint8_t { field = 0, white = 1, dark = 2, other = 3 };

inline const char* colorClassName(ColorClass c)
{
  switch(c)
  {
    case ColorClass::field: return "field";
    case ColorClass::white: return "white";
    case ColorClass::dark: return "dark";
    default: return "other";
  }
}

struct FieldColor
{
  bool valid = false;      ///< false: no field colour found (no field in view); nothing is field
  float y = 0.f;           ///< mean field luminance of the frame
  float u = 128.f;         ///< mean field chroma
  float v = 128.f;
  float ySpread = 0.f;     ///< std of the field luminance samples
  float chromaSpread = 0.f;  ///< std of the field chroma samples (per axis, pooled)
  float support = 0.f;     ///< share of the samples (below the horizon) that matched the field colour
  int samples = 0;         ///< samples used for the estimate

  // classification thresholds, set by FieldColorProvider (integers, chroma scaled by 256)
  int fieldYMin = 256, fieldYMax = -1;  ///< field luminance range
  int scaleYMin = 1, scaleYMax = 1;     ///< luminance range over which chroma scales with y
  int gu = 0, gv = 0;                   ///< unit field chroma direction * 256
  int alongPerY = 0;                    ///< min along-component * 256 per unit of (clamped) y
  int acrossBase = 0, acrossPerY = 0;   ///< max across-component * 256: base + perY * (clamped) y
  int whiteYMin = 256;                  ///< white: y >= this ...
  int whiteChroma2 = 0;                 ///< ... and |c|^2 <= this
  int darkYMax = -1;                    ///< dark: y <= this (and not field)

  ColorClass classify(int Y, int U, int V) const
  {
    const int cu = U - 128, cv = V - 128;
    if(Y >= fieldYMin && Y <= fieldYMax)
    {
      const int yc = std::clamp(Y, scaleYMin, scaleYMax);
      const int along = cu * gu + cv * gv;
      const int across = std::abs(cu * gv - cv * gu);
      if(along >= alongPerY * yc && across <= acrossBase + acrossPerY * yc)
        return ColorClass::field;
    }
    if(Y >= whiteYMin && cu * cu + cv * cv <= whiteChroma2)
      return ColorClass::white;
    if(Y <= darkYMax)
      return ColorClass::dark;
    return ColorClass::other;
  }
  bool isField(int Y, int U, int V) const { return classify(Y, U, V) == ColorClass::field; }
};
