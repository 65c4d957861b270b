#pragma once
// Vertical scan lines below the horizon with field / white / dark / other
// segments (ScanLineScanner); column density follows the expected ball size.
#include "eeball/framework/Module.h"
#include "eeball/perception/ScanLineScanner.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/FieldColor.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ScanLines.h"

MODULE(ScanLinesProvider,
  REQUIRES(Image),
  REQUIRES(CameraInfo),
  REQUIRES(CameraMatrix),
  REQUIRES(FieldColor),
  PROVIDES(ScanLines),
  LOADS_PARAMETERS(eeball::ScanLineParams, parameters));  // declared with defaults and ranges in ScanLineScanner.h

class ScanLinesProvider : public ScanLinesProviderBase
{
public:
  void init() override;
  void update(ScanLines& scanLines) override;
  const eeball::ScanLineParams& params() const { return scanner.params; }

private:
  eeball::ScanLineScanner scanner;
  eeball::geometry::CameraModel camera;
};
