#include "eeball/perception/FieldBoundaryProvider.h"

void FieldBoundaryProvider::init() { detector.params = parameters; }

void FieldBoundaryProvider::update(FieldBoundary& fieldBoundary)
{
  detector.detect(theScanLines, theCameraInfo.width, fieldBoundary);
}

MAKE_MODULE(FieldBoundaryProvider)
