#include "eeball/perception/ScanLinesProvider.h"

void ScanLinesProvider::init() { scanner.params = parameters; }

void ScanLinesProvider::update(ScanLines& scanLines)
{
  if(!camera.set(theCameraInfo, theCameraMatrix))
    camera.valid = false;
  scanner.scan(theImage, camera, theFieldColor, scanLines);
}

MAKE_MODULE(ScanLinesProvider)
