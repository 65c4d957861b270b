#include "eeball/perception/CandidatePipeline.h"

#include <chrono>

namespace eeball
{
namespace
{
using Clock = std::chrono::steady_clock;
double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }
}  // namespace

void CandidatePipeline::run(const Image& image, const CameraInfo& info, const CameraMatrix& matrix,
                            const BallPrediction* prediction, bool extractPatches)
{
  const auto t0 = Clock::now();
  if(!camera.set(info, matrix))
    camera.valid = false;
  fieldColor.estimate(image, camera, color);
  const auto t1 = Clock::now();
  scanLines.scan(image, camera, color, lines);
  const auto t2 = Clock::now();
  fieldBoundary.detect(lines, image.width(), boundary);
  const auto t3 = Clock::now();
  ballCandidates.detect(image, camera, color, lines, boundary, prediction, candidates);
  const auto t4 = Clock::now();
  if(extractPatches)
    patches.extract(image, candidates, ballPatches);
  else
    ballPatches.patches.clear();
  const auto t5 = Clock::now();
  timing.fieldColorUs = us(t0, t1);
  timing.scanLinesUs = us(t1, t2);
  timing.fieldBoundaryUs = us(t2, t3);
  timing.candidatesUs = us(t3, t4);
  timing.patchesUs = us(t4, t5);
}
}  // namespace eeball
