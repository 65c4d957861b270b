#pragma once
// One 32x32 RGB patch per ball candidate, in candidate order (BallPatchProvider).
// Patch coordinates (px, py) in 0..32 (pixel i covers [i, i+1), its centre at
// i + 0.5) map to continuous image coordinates by
//   imageX = originX + px * size / 32,  imageY = originY + py * size / 32.
//
// Every patch's box is set by the provider; its pixels may be cut lazily, on first use through
// pixels(i): the detector stops at the first accepted ball, so the patches behind it are never cut
// (BallPatchProvider.lazy). A representation filled by hand (tests) has no cutter and holds
// every patch's pixels.
#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

struct BallPatch
{
  static constexpr int side = 32;
  static constexpr int channels = 3;
  alignas(32) std::array<uint8_t, side * side * channels> rgb{};  ///< HWC, row-major, R G B

  float originX = 0.f;    ///< image position of the patch's top-left corner (continuous px)
  float originY = 0.f;
  float size = 0.f;       ///< side of the square box in image px
  int candidateIndex = -1;  ///< index into BallCandidates::candidates

  float toImageX(float px) const { return originX + px * size / side; }
  float toImageY(float py) const { return originY + py * size / side; }
  float toPatchX(float ix) const { return (ix - originX) * side / size; }
  float toPatchY(float iy) const { return (iy - originY) * side / size; }
  const uint8_t* data() const { return rgb.data(); }
};
static_assert(sizeof(BallPatch) % 32 == 0, "patches must stay 32-byte aligned in a vector");

struct BallPatches
{
  /// Same order as BallCandidates; capacity reused across frames. The boxes are always set, the pixels
  /// only where cut (use pixels(i)). Mutable: pixels(i) fills a patch in on first use.
  mutable std::vector<BallPatch> patches;
  /// Set by a lazy provider for this frame: cuts the pixels of one patch (its box is set). Empty: every
  /// patch already holds its pixels.
  std::function<void(BallPatch&)> cutPixels;
  mutable std::vector<uint8_t> hasPixels;  ///< per patch, while cutPixels is set

  std::size_t size() const { return patches.size(); }
  /// Patches cut lazily this frame.
  int cutCount() const { return static_cast<int>(std::count(hasPixels.begin(), hasPixels.end(), uint8_t(1))); }

  /// Patch i with its pixels (cut now if not yet). Not for concurrent callers on one frame.
  const BallPatch& pixels(std::size_t i) const
  {
    BallPatch& p = patches[i];
    if(cutPixels && i < hasPixels.size() && !hasPixels[i])
    {
      cutPixels(p);
      hasPixels[i] = 1;
    }
    return p;
  }
  /// Every patch with its pixels (tools that write all patches).
  void cutAll() const
  {
    for(std::size_t i = 0; i < patches.size(); ++i)
      pixels(i);
  }
};
