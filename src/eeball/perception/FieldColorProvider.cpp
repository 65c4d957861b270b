#include "eeball/perception/FieldColorProvider.h"

void FieldColorProvider::init() { estimator.params = parameters; }

void FieldColorProvider::update(FieldColor& fieldColor)
{
  if(!camera.set(theCameraInfo, theCameraMatrix))
    camera.valid = false;
  estimator.estimate(theImage, camera, fieldColor);
}

MAKE_MODULE(FieldColorProvider)
