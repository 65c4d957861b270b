#pragma once
// Ball hypotheses from the scan lines (BallCandidateDetector): non-field runs
// below the field boundary that fit the expected ball diameter (from
// CameraMatrix and CameraInfo), refined by a horizontal and a vertical scan,
// merged, ordered by plausibility and capped; the predicted ball comes first.
#include "eeball/framework/Module.h"
#include "eeball/perception/BallCandidateDetector.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/FieldBoundary.h"
#include "eeball/representations/FieldColor.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ScanLines.h"

MODULE(BallCandidateProvider,
  REQUIRES(Image),
  REQUIRES(CameraInfo),
  REQUIRES(CameraMatrix),
  REQUIRES(FieldColor),
  REQUIRES(ScanLines),
  REQUIRES(FieldBoundary),
  REQUIRES(BallPrediction),                               // the ball model's ball in this image (BallPredictionProvider)
  PROVIDES(BallCandidates),
  LOADS_PARAMETERS(eeball::BallCandidateParams, parameters));  // declared with defaults and ranges in BallCandidateDetector.h

class BallCandidateProvider : public BallCandidateProviderBase
{
public:
  void init() override;
  void update(BallCandidates& ballCandidates) override;
  const eeball::BallCandidateParams& params() const { return detector.params; }

private:
  eeball::BallCandidateDetector detector;
  eeball::geometry::CameraModel camera;
};
