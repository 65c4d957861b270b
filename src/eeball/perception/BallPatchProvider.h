#pragma once
// One 32x32 RGB patch per ball candidate (PatchExtractor): a square of side
// 2 * patchScale * radius, YUYV -> RGB and resampled, outside filled neutral,
// with the patch-to-image transform kept.
#include "eeball/framework/Module.h"
#include "eeball/perception/PatchExtractor.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/Image.h"

MODULE(BallPatchProvider,
  REQUIRES(Image),
  REQUIRES(BallCandidates),
  PROVIDES(BallPatches),
  PARAMETER(float, patchScale, 1.5f, 0.5f, 5.f),   // box side = 2 * patchScale * radius
  PARAMETER(int, minBoxSize, 6, 2, 1000),           // px
  PARAMETER(int, fillValue, 128, 0, 255));          // R = G = B outside the image

class BallPatchProvider : public BallPatchProviderBase
{
public:
  void init() override;
  void update(BallPatches& ballPatches) override;
  const eeball::PatchParams& params() const { return extractor.params; }

private:
  eeball::PatchExtractor extractor;
};
