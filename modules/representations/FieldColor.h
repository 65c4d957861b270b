#pragma once
// Per-frame estimate of the field (carpet) colour and the colour classes that
// the scan lines use. FieldColorProvider fills it from the YUYV image; the
// lookup table makes the per-pixel classification one load.
#include <array>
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
  static constexpr int yBits = 5, uBits = 5, vBits = 5;  ///< LUT resolution per channel (bits kept)

  bool valid = false;      ///< false: no field colour found (no field in view); everything is "other"
  float y = 0.f;           ///< mean field luminance of the frame
  float u = 128.f;         ///< mean field chroma
  float v = 128.f;
  float ySpread = 0.f;     ///< std of the field luminance samples
  float support = 0.f;     ///< share of the samples (below the horizon) that matched the field colour
  int samples = 0;         ///< samples used for the estimate

  /// Colour class (ColorClass values) per (y >> 3, u >> 3, v >> 3); filled by FieldColorProvider.
  using Lut = std::array<uint8_t, 1 << (yBits + uBits + vBits)>;
  Lut lut{};

  static int lutIndex(uint8_t y, uint8_t u, uint8_t v)
  {
    return ((y >> (8 - yBits)) << (uBits + vBits)) | ((u >> (8 - uBits)) << vBits) | (v >> (8 - vBits));
  }
  ColorClass classify(uint8_t y, uint8_t u, uint8_t v) const
  {
    return static_cast<ColorClass>(lut[lutIndex(y, u, v)]);
  }
  bool isField(uint8_t y, uint8_t u, uint8_t v) const { return lut[lutIndex(y, u, v)] == 0; }
};
