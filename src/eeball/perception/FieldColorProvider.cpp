#include "eeball/perception/FieldColorProvider.h"

void FieldColorProvider::init()
{
  eeball::FieldColorParams& p = estimator.params;
  p.sampleStep = sampleStep;
  p.minSupport = minSupport;
  p.minFieldChroma = minFieldChroma;
  p.strongFieldChroma = strongFieldChroma;
  p.minAlong = minAlong;
  p.acrossTolerance = acrossTolerance;
  p.acrossSpread = acrossSpread;
  p.acrossRel = acrossRel;
  p.fieldYMinFactor = fieldYMinFactor;
  p.fieldYMaxFactor = fieldYMaxFactor;
  p.whiteYFactor = whiteYFactor;
  p.whiteYMinDelta = whiteYMinDelta;
  p.whiteChromaMax = whiteChromaMax;
  p.darkYFactor = darkYFactor;
}

void FieldColorProvider::update(FieldColor& fieldColor)
{
  if(!camera.set(theCameraInfo, theCameraMatrix))
    camera.valid = false;
  estimator.estimate(theImage, camera, fieldColor);
}

MAKE_MODULE(FieldColorProvider)
