#pragma once
// Field colour estimate per frame from the YUYV image: a chroma histogram of
// grid samples below the horizon, its green peak, the robust mean there, and
// a colour-class lookup table derived from it. Lighting changes scale
// luminance and chroma together, so the field test compares a pixel's chroma
// with the field chroma scaled by the pixel's luminance ratio.
#include "perception/geometry/CameraGeometry.h"
#include "representations/FieldColor.h"
#include "representations/Image.h"

namespace eeball
{
struct FieldColorParams
{
  int sampleStep = 8;                  ///< grid spacing of the samples, px
  float minSupport = 0.08f;            ///< share of samples that must match the peak, else invalid
  float minFieldChroma = 5.f;          ///< |field chroma - 128| below this is not a field colour
  float fieldChromaTolerance = 12.f;   ///< max chroma distance to the luminance-scaled field chroma
  float fieldChromaToleranceRel = 0.35f;  ///< ... plus this share of |field chroma|
  float fieldYMinFactor = 0.4f;        ///< field luminance range: [f * y, ...]
  float fieldYMaxFactor = 1.8f;        ///< ... [..., f * y]
  float whiteYFactor = 1.3f;           ///< white: y >= max(f * field y, field y + whiteYMinDelta)
  float whiteYMinDelta = 25.f;
  float whiteChromaMax = 26.f;         ///< white: |chroma - 128| <= this
  float darkYFactor = 0.65f;           ///< dark: y <= f * field y (and not field)

  template<class V> void visit(V&& v)
  {
    v("sampleStep", sampleStep, 1, 64);
    v("minSupport", minSupport, 0.f, 1.f);
    v("minFieldChroma", minFieldChroma, 0.f, 128.f);
    v("fieldChromaTolerance", fieldChromaTolerance, 0.f, 128.f);
    v("fieldChromaToleranceRel", fieldChromaToleranceRel, 0.f, 4.f);
    v("fieldYMinFactor", fieldYMinFactor, 0.f, 1.f);
    v("fieldYMaxFactor", fieldYMaxFactor, 1.f, 10.f);
    v("whiteYFactor", whiteYFactor, 1.f, 10.f);
    v("whiteYMinDelta", whiteYMinDelta, 0.f, 255.f);
    v("whiteChromaMax", whiteChromaMax, 0.f, 128.f);
    v("darkYFactor", darkYFactor, 0.f, 1.f);
  }
};

class FieldColorEstimator
{
public:
  FieldColorParams params;

  /// camera may be invalid: then the whole image is sampled.
  void estimate(const Image& image, const geometry::CameraModel& camera, FieldColor& out);

  /// Fills out.lut from out.y/u/v and params (also used by tests).
  void buildLut(FieldColor& out) const;

private:
  float lutY = -1.f, lutU = -1.f, lutV = -1.f;  ///< colour the cached LUT was built for
  bool lutValid = false;
  FieldColor::Lut cached{};
};
}  // namespace eeball
