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
  USES(BallPrediction),                                   // previous frame's ball, no ordering edge
  PROVIDES(BallCandidates),
  PARAMETER(float, ballRadius, 0.05f, 0.01f, 1.f),        // m
  PARAMETER(float, minRadius, 2.0f, 0.f, 100.f),          // px: smaller expected balls are not looked for
  PARAMETER(float, minRunRatio, 0.3f, 0.f, 2.f),          // run length / expected diameter, lower bound
  PARAMETER(float, minBorderRatio, 0.12f, 0.f, 2.f),      // lower bound for chords of balls cut by the side borders
  PARAMETER(float, maxRunRatio, 1.4f, 0.5f, 10.f),        // upper bound; longer runs: tried from the bottom up
  PARAMETER(float, maxGapRatio, 0.2f, 0.f, 2.f),          // field gaps up to this * radius are bridged
  PARAMETER(float, minWidthRatio, 0.45f, 0.f, 2.f),       // horizontal extent / expected diameter, lower bound
  PARAMETER(float, maxWidthRatio, 1.5f, 0.5f, 10.f),      // upper bound
  PARAMETER(int, maxTriesPerRun, 6, 0, 50),               // positions tried along a too-long run
  PARAMETER(int, fieldStop, 2, 1, 10),                    // consecutive field px (>= 0.2 radius) ending a refinement scan
  PARAMETER(float, centreChordRatio, 0.85f, 0.f, 2.f),   // a bounded chord this wide (of the diameter) fixes the centre row
  PARAMETER(float, minOnLineRatio, 0.75f, 0.f, 2.f),      // height / diameter when the width is unbounded (ball on a line)
  PARAMETER(bool, allowOnLineMergedAbove, true),          // also unbounded width + merged above (far balls at the boundary) ...
  PARAMETER(float, onLineMergedMaxRadius, 8.f, 0.f, 1000.f),  // ... up to this expected radius, px
  PARAMETER(float, mergeRatio, 1.0f, 0.f, 5.f),           // closer than this * radius: duplicates
  PARAMETER(float, boundaryMarginRatio, 1.0f, 0.f, 10.f), // runs may start this * radius above the boundary
  PARAMETER(float, minScore, 0.05f, 0.f, 1.f),            // weaker hypotheses are dropped
  PARAMETER(int, maxCandidates, 80, 1, 200),              // cap, prediction included
  PARAMETER(bool, usePrediction, true));                  // seed with BallPrediction when valid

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
