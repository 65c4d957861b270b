#pragma once
// Field colour estimate per frame from the YUYV or NV12 image: a chroma histogram of
// grid samples below the horizon, its green peak, the robust mean there, and
// the colour-class thresholds derived from it (see FieldColor.h).
#include "eeball/perception/geometry/CameraGeometry.h"
#include "eeball/representations/FieldColor.h"
#include "eeball/representations/Image.h"

namespace eeball
{
struct FieldColorParams
{
  int sampleStep = 8;                  ///< grid spacing of the samples, px
  float minSupport = 0.08f;            ///< share of samples that must match the peak, else invalid
  float minFieldChroma = 6.f;          ///< greenness (128 - u) + (128 - v) of a field colour sample at least
  float strongFieldChroma = 25.f;      ///< bins at least this green are preferred for the peak
  float minAlong = 0.5f;               ///< field: chroma along the field chroma >= this * |g| * s
  float acrossTolerance = 3.f;         ///< field: chroma across <= this + acrossSpread * spread + acrossRel * |g| * s
  float acrossSpread = 2.5f;
  float acrossRel = 0.3f;
  float fieldYMinFactor = 0.5f;        ///< field luminance range: [f * y, ...]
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
    v("strongFieldChroma", strongFieldChroma, 0.f, 255.f);
    v("minAlong", minAlong, 0.f, 1.f);
    v("acrossTolerance", acrossTolerance, 0.f, 128.f);
    v("acrossSpread", acrossSpread, 0.f, 10.f);
    v("acrossRel", acrossRel, 0.f, 4.f);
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

  /// Sets the classification thresholds of out from out.y/u/v/spreads and params.
  void setThresholds(FieldColor& out) const;
};
}  // namespace eeball
