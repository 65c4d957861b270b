// The avx2 level: the kernels of Kernels.h instantiated for this instruction set.
#include "Kernels.h"
#include "Levels.h"

namespace eeball::cnn::detail
{
namespace
{
void featuresImpl(const Packed& p, const std::uint8_t* patch, Buffers& b) { kernels::features<kernels::VAvx, kernels::VSseFma, false>(p, patch, b); }
float stage1Impl(const Packed& p, const std::uint8_t* patch, Buffers& b) { return kernels::features<kernels::VAvx, kernels::VSseFma, true>(p, patch, b); }
void stage2Impl(const Packed& p, Buffers& b, float* out4) { kernels::stage2<kernels::VAvx, kernels::VSseFma>(p, b, out4); }
} // namespace
const LevelFns kAvx2 = {featuresImpl, stage1Impl, stage2Impl};
} // namespace eeball::cnn::detail
