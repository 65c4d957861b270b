#pragma once
// One 32x32 RGB patch per ball candidate, in candidate order (BallPatchProvider).
// Patch coordinates (px, py) in 0..32 (pixel i covers [i, i+1), its centre at
// i + 0.5) map to continuous image coordinates by
//   imageX = originX + px * size / 32,  imageY = originY + py * size / 32.
#include <array>
#include <cstdint>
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
  std::vector<BallPatch> patches;  ///< same order as BallCandidates; capacity reused across frames
};
