#pragma once
// The entry points of one SIMD level (Levels.h) from the kernels of Kernels.h, for the vector types
// V (the level's width) and V4 (its 4-wide type). Included only by the level's own translation unit
// (Level_<level>.cpp, compiled with that level's flags); internal linkage, so no copy compiled for
// one instruction set can be picked by the linker for another.
#include "Kernels.h"
#include "Levels.h"

namespace eeball::cnn::detail
{
namespace
{
template <class V, class V4>
struct EntryPoints
{
  static void features(const Packed& p, const std::uint8_t* patch, Buffers& b)
  {
    kernels::features<V, V4, false>(p, patch, b, b.f);
  }
  static float stage1(const Packed& p, const std::uint8_t* patch, Buffers& b)
  {
    return kernels::features<V, V4, true>(p, patch, b, b.f);
  }
  static void stage2(const Packed& p, Buffers& b, float* out4) { kernels::stage2<V, V4>(p, b.f, b, out4); }
  static void stage1Batch(const Packed& p, const std::uint8_t* const* patches, int n, Buffers& b, float* features,
                          float* logits)
  {
    for(int i = 0; i < n; ++i)
      logits[i] = kernels::features<V, V4, true>(p, patches[i], b, features + i * kFeatureFloats);
  }
  static void stage2From(const Packed& p, const float* features, Buffers& b, float* out4)
  {
    kernels::stage2<V, V4>(p, features, b, out4);
  }
  static constexpr LevelFns fns() { return {features, stage1, stage2, stage1Batch, stage2From}; }
};
} // namespace
} // namespace eeball::cnn::detail
