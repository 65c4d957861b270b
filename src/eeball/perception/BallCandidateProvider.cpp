#include "eeball/perception/BallCandidateProvider.h"

void BallCandidateProvider::init() { detector.params = parameters; }

void BallCandidateProvider::update(BallCandidates& ballCandidates)
{
  if(!camera.set(theCameraInfo, theCameraMatrix))
    camera.valid = false;
  detector.detect(theImage, camera, theFieldColor, theScanLines, theFieldBoundary, &theBallPrediction,
                  ballCandidates);
}

MAKE_MODULE(BallCandidateProvider)
