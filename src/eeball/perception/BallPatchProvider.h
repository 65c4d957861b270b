#pragma once
// One 32x32 RGB patch per ball candidate (PatchExtractor): a square of side
// 2 * patchScale * radius, YUYV -> RGB and resampled, outside filled neutral,
// with the patch-to-image transform kept. lazy (default): only the boxes here, each
// patch's pixels cut when a consumer first asks (BallPatches::pixels), so the patches
// behind the first accepted ball cost nothing; their time shows in the consumer.
#include "eeball/framework/Module.h"
#include "eeball/perception/PatchExtractor.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/Image.h"

MODULE(BallPatchProvider,
  REQUIRES(Image),
  REQUIRES(BallCandidates),
  PROVIDES(BallPatches),
  PARAMETER(bool, lazy, true),                         // false: every patch's pixels cut here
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
