#pragma once
// Entry points of the SIMD levels (each compiled in its own translation unit).
#include <cstdint>

#include "Layout.h"

namespace eeball::cnn::detail
{
struct LevelFns
{
  void (*features)(const Packed&, const std::uint8_t*, Buffers&); // the features alone (full pass)
  float (*stage1)(const Packed&, const std::uint8_t*, Buffers&); // the features and the exit logit
  void (*stage2)(const Packed&, Buffers&, float* out4); // out4[0] is the logit
  /// stage 1 of n patches: patch i's features into features + i * kFeatureFloats, its exit logit into logits[i]
  void (*stage1Batch)(const Packed&, const std::uint8_t* const* patches, int n, Buffers&, float* features,
                      float* logits);
  void (*stage2From)(const Packed&, const float* features, Buffers&, float* out4); // stage 2 on given features
};
#ifdef EEBALL_CNN_HAVE_SSE42
extern const LevelFns kSse42;
#endif
#ifdef EEBALL_CNN_HAVE_AVX2
extern const LevelFns kAvx2;
#endif
#ifdef EEBALL_CNN_HAVE_NEON
extern const LevelFns kNeon;
#endif
} // namespace eeball::cnn::detail
