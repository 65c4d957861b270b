#pragma once
// The candidate stage as one call: field colour, scan lines, field boundary,
// ball candidates, patches - the same classes the modules wrap, in the order
// the module graph runs them. Used by extract_candidates and the tests.
#include <cstdint>

#include "eeball/perception/BallCandidateDetector.h"
#include "eeball/perception/FieldBoundaryDetector.h"
#include "eeball/perception/FieldColorEstimator.h"
#include "eeball/perception/PatchExtractor.h"
#include "eeball/perception/ScanLineScanner.h"
#include "eeball/perception/geometry/CameraGeometry.h"

namespace eeball
{
struct CandidateTiming
{
  double fieldColorUs = 0, scanLinesUs = 0, fieldBoundaryUs = 0, candidatesUs = 0, patchesUs = 0;
  double candidateStageUs() const { return fieldColorUs + scanLinesUs + fieldBoundaryUs + candidatesUs; }
  double totalUs() const { return candidateStageUs() + patchesUs; }
};

class CandidatePipeline
{
public:
  FieldColorEstimator fieldColor;
  ScanLineScanner scanLines;
  FieldBoundaryDetector fieldBoundary;
  BallCandidateDetector ballCandidates;
  PatchExtractor patches;

  // results of the last run
  geometry::CameraModel camera;
  FieldColor color;
  ScanLines lines;
  FieldBoundary boundary;
  BallCandidates candidates;
  BallPatches ballPatches;
  CandidateTiming timing;

  void run(const Image& image, const CameraInfo& info, const CameraMatrix& matrix,
           const BallPrediction* prediction = nullptr, bool extractPatches = true);
};
}  // namespace eeball
