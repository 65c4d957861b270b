// The avx2 level: the kernels of Kernels.h instantiated for this instruction set.
#include "Kernels.h"
#include "Levels.h"

namespace eeball::cnn::detail
{
namespace
{
using V = kernels::VAvx;
using V4 = kernels::VSseFma;
void featuresImpl(const Packed& p, const std::uint8_t* patch, Buffers& b) { kernels::features<V, V4, false>(p, patch, b, b.f); }
float stage1Impl(const Packed& p, const std::uint8_t* patch, Buffers& b) { return kernels::features<V, V4, true>(p, patch, b, b.f); }
void stage2Impl(const Packed& p, Buffers& b, float* out4) { kernels::stage2<V, V4>(p, b.f, b, out4); }
void stage1BatchImpl(const Packed& p, const std::uint8_t* const* patches, int n, Buffers& b, float* features,
                     float* logits)
{
  for(int i = 0; i < n; ++i)
    logits[i] = kernels::features<V, V4, true>(p, patches[i], b, features + i * kFeatureFloats);
}
void stage2FromImpl(const Packed& p, const float* features, Buffers& b, float* out4) { kernels::stage2<V, V4>(p, features, b, out4); }
} // namespace
const LevelFns kAvx2 = {featuresImpl, stage1Impl, stage2Impl, stage1BatchImpl, stage2FromImpl};
} // namespace eeball::cnn::detail
