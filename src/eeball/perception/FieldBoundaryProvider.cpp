#include "eeball/perception/FieldBoundaryProvider.h"

void FieldBoundaryProvider::init()
{
  detector.params.minFieldRun = minFieldRun;
  detector.params.minColumnsWithField = minColumnsWithField;
  detector.params.margin = margin;
}

void FieldBoundaryProvider::update(FieldBoundary& fieldBoundary)
{
  detector.detect(theScanLines, theCameraInfo.width, fieldBoundary);
}

MAKE_MODULE(FieldBoundaryProvider)
