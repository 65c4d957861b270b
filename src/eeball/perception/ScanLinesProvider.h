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
  PARAMETER(int, spacing, 4, 2, 64),                     // px between the finest columns
  PARAMETER(int, maxLevel, 4, 0, 6),                     // coarsest columns spacing * 2^maxLevel apart
  PARAMETER(float, spacingPerRadius, 1.0f, 0.1f, 10.f),  // column spacing S suffices where S <= this * radius
  PARAMETER(float, yStepPerRadius, 0.15f, 0.f, 2.f),     // vertical step = this * radius, >= 1 px ...
  PARAMETER(int, maxYStep, 4, 1, 16),                    // ... and <= this
  PARAMETER(float, ballRadius, 0.05f, 0.01f, 1.f));      // m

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
