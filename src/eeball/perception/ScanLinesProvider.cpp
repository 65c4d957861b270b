#include "eeball/perception/ScanLinesProvider.h"

void ScanLinesProvider::init()
{
  eeball::ScanLineParams& p = scanner.params;
  p.spacing = spacing;
  p.maxLevel = maxLevel;
  p.spacingPerRadius = spacingPerRadius;
  p.yStepPerRadius = yStepPerRadius;
  p.maxYStep = maxYStep;
  p.ballRadius = ballRadius;
}

void ScanLinesProvider::update(ScanLines& scanLines)
{
  if(!camera.set(theCameraInfo, theCameraMatrix))
    camera.valid = false;
  scanner.scan(theImage, camera, theFieldColor, scanLines);
}

MAKE_MODULE(ScanLinesProvider)
