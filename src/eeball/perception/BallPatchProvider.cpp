#include "eeball/perception/BallPatchProvider.h"

void BallPatchProvider::init() { extractor.params = parameters; }

void BallPatchProvider::update(BallPatches& ballPatches)
{
  extractor.extract(theImage, theBallCandidates, ballPatches);
}

MAKE_MODULE(BallPatchProvider)
