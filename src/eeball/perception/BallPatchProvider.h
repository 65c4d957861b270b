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
  LOADS_PARAMETERS(eeball::PatchParams, parameters));  // declared with defaults and ranges in PatchExtractor.h

class BallPatchProvider : public BallPatchProviderBase
{
public:
  void init() override;
  void update(BallPatches& ballPatches) override;
  const eeball::PatchParams& params() const { return extractor.params; }

private:
  eeball::PatchExtractor extractor;
};
