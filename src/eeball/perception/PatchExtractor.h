#pragma once
// A square box around each candidate (side = 2 * patchScale * radius, integer
// aligned), resampled to 32x32 in YUV (sampled at 32 m x 32 m cell centres and
// averaged m x m, m = 1..4, when shrinking; bilinear when enlarging) and
// converted to RGB (full-range BT.601 YCbCr, as image/YuyvConversion). Parts outside the
// image are filled with a neutral value. The patch keeps the exact box it was cut from, so
// patch coordinates map back: image = origin + patch * size / 32.
#include <vector>

#include <opencv2/core.hpp>

#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/Image.h"

namespace eeball
{
struct PatchParams
{
  float patchScale = 1.5f;   ///< box side = 2 * patchScale * candidate radius
  int minBoxSize = 6;        ///< px
  int fillValue = 128;       ///< R = G = B of pixels outside the image

  template<class V> void visit(V&& v)
  {
    v("patchScale", patchScale, 0.5f, 5.f);
    v("minBoxSize", minBoxSize, 2, 1000);
    v("fillValue", fillValue, 0, 255);
  }
};

class PatchExtractor
{
public:
  PatchParams params;
  void extract(const Image& image, const BallCandidates& candidates, BallPatches& out);
  /// One patch for a box (origin x0, y0, side s in px), also used by tests.
  void extractBox(const Image& image, int x0, int y0, int s, BallPatch& patch);

private:
  std::vector<uint8_t> boxBuffer;  ///< reused buffers
  cv::Mat yuv32;
  std::vector<int> xs;
};
}  // namespace eeball
