#include "eeball/perception/BallPatchProvider.h"

void BallPatchProvider::init() { extractor.params = parameters; }

void BallPatchProvider::update(BallPatches& ballPatches)
{
  if(!lazy)
  {
    extractor.extract(theImage, theBallCandidates, ballPatches);
    return;
  }
  // boxes now, pixels when a consumer asks (BallPatches::pixels); the image stays valid for the frame
  extractor.boxes(theBallCandidates, ballPatches);
  ballPatches.hasPixels.assign(ballPatches.patches.size(), 0);
  if(!ballPatches.cutPixels)
    ballPatches.cutPixels = [this](BallPatch& p) { extractor.cut(theImage, p); };
}

MAKE_MODULE(BallPatchProvider)
