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
  LOADS_PARAMETERS(eeball::FieldBoundaryParams, parameters));  // declared with defaults and ranges in FieldBoundaryDetector.h

class FieldBoundaryProvider : public FieldBoundaryProviderBase
{
public:
  void init() override;
  void update(FieldBoundary& fieldBoundary) override;
  const eeball::FieldBoundaryParams& params() const { return detector.params; }

private:
  eeball::FieldBoundaryDetector detector;
};
