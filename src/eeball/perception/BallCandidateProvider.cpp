#include "eeball/perception/BallCandidateProvider.h"

void BallCandidateProvider::init()
{
  eeball::BallCandidateParams& p = detector.params;
  p.ballRadius = ballRadius;
  p.minRadius = minRadius;
  p.minRunRatio = minRunRatio;
  p.minBorderRatio = minBorderRatio;
  p.maxRunRatio = maxRunRatio;
  p.maxGapRatio = maxGapRatio;
  p.minWidthRatio = minWidthRatio;
  p.maxWidthRatio = maxWidthRatio;
  p.maxTriesPerRun = maxTriesPerRun;
  p.fieldStop = fieldStop;
  p.centreChordRatio = centreChordRatio;
  p.minOnLineRatio = minOnLineRatio;
  p.allowOnLineMergedAbove = allowOnLineMergedAbove;
  p.onLineMergedMaxRadius = onLineMergedMaxRadius;
  p.mergeRatio = mergeRatio;
  p.boundaryMarginRatio = boundaryMarginRatio;
  p.minScore = minScore;
  p.maxCandidates = maxCandidates;
  p.usePrediction = usePrediction;
}

void BallCandidateProvider::update(BallCandidates& ballCandidates)
{
  if(!camera.set(theCameraInfo, theCameraMatrix))
    camera.valid = false;
  detector.detect(theImage, camera, theFieldColor, theScanLines, theFieldBoundary, &theBallPrediction,
                  ballCandidates);
}

MAKE_MODULE(BallCandidateProvider)
