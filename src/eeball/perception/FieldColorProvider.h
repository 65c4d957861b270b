#pragma once
// Field colour of the current image and the colour classes derived from it
// (FieldColorEstimator): histogram peak of greenish samples below the horizon.
#include "eeball/framework/Module.h"
#include "eeball/perception/FieldColorEstimator.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/FieldColor.h"
#include "eeball/representations/Image.h"

MODULE(FieldColorProvider,
  REQUIRES(Image),
  REQUIRES(CameraInfo),
  REQUIRES(CameraMatrix),
  PROVIDES(FieldColor),
  PARAMETER(int, sampleStep, 8, 1, 64),                   // px between samples
  PARAMETER(float, minSupport, 0.08f, 0.f, 1.f),          // share of samples at the peak, else invalid
  PARAMETER(float, minFieldChroma, 6.f, 0.f, 128.f),      // greenness (128-u)+(128-v) of a field sample at least
  PARAMETER(float, strongFieldChroma, 25.f, 0.f, 255.f),  // peak search prefers bins at least this green
  PARAMETER(float, minAlong, 0.5f, 0.f, 1.f),            // field: chroma along g >= this * |g| * y/fieldY
  PARAMETER(float, acrossTolerance, 3.f, 0.f, 128.f),     // field: chroma across g <= this ...
  PARAMETER(float, acrossSpread, 2.5f, 0.f, 10.f),        // ... + this * field chroma std ...
  PARAMETER(float, acrossRel, 0.3f, 0.f, 4.f),            // ... + this * |g| * y/fieldY
  PARAMETER(float, fieldYMinFactor, 0.5f, 0.f, 1.f),      // field luminance >= this * field y
  PARAMETER(float, fieldYMaxFactor, 1.8f, 1.f, 10.f),     // field luminance <= this * field y
  PARAMETER(float, whiteYFactor, 1.3f, 1.f, 10.f),        // white: y >= max(this * field y, field y + delta)
  PARAMETER(float, whiteYMinDelta, 25.f, 0.f, 255.f),
  PARAMETER(float, whiteChromaMax, 26.f, 0.f, 128.f),     // white: |chroma - 128| <= this
  PARAMETER(float, darkYFactor, 0.65f, 0.f, 1.f));        // dark: y <= this * field y

class FieldColorProvider : public FieldColorProviderBase
{
public:
  void init() override;
  void update(FieldColor& fieldColor) override;
  const eeball::FieldColorParams& params() const { return estimator.params; }

private:
  eeball::FieldColorEstimator estimator;
  eeball::geometry::CameraModel camera;
};
