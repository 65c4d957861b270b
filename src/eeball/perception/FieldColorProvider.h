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
  LOADS_PARAMETERS(eeball::FieldColorParams, parameters));  // declared with defaults and ranges in FieldColorEstimator.h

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
