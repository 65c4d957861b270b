#include "eeball/perception/BallPatchProvider.h"

void BallPatchProvider::init()
{
  extractor.params.patchScale = patchScale;
  extractor.params.minBoxSize = minBoxSize;
  extractor.params.fillValue = fillValue;
}

void BallPatchProvider::update(BallPatches& ballPatches)
{
  extractor.extract(theImage, theBallCandidates, ballPatches);
}

MAKE_MODULE(BallPatchProvider)
