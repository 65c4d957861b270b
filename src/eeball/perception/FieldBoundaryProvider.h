#pragma once
// Upper limit of the field in the image (FieldBoundaryDetector): convex
// minorant of the top ends of the topmost field segments of the scan lines.
#include "eeball/framework/Module.h"
#include "eeball/perception/FieldBoundaryDetector.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/FieldBoundary.h"
#include "eeball/representations/ScanLines.h"

MODULE(FieldBoundaryProvider,
  REQUIRES(CameraInfo),
  REQUIRES(ScanLines),
  PROVIDES(FieldBoundary),
  PARAMETER(int, minFieldRun, 6, 1, 100),                    // px of field in one segment to count
  PARAMETER(float, minColumnsWithField, 0.15f, 0.f, 1.f),    // share of columns with field, else invalid
  PARAMETER(int, margin, 0, 0, 100));                        // px the boundary is moved up

class FieldBoundaryProvider : public FieldBoundaryProviderBase
{
public:
  void init() override;
  void update(FieldBoundary& fieldBoundary) override;
  const eeball::FieldBoundaryParams& params() const { return detector.params; }

private:
  eeball::FieldBoundaryDetector detector;
};
