// The neon level (AArch64 Advanced SIMD): the kernels of Kernels.h instantiated for VNeon (VectorsNeon.h).
#include "LevelEntryPoints.h"

namespace eeball::cnn::detail
{
const LevelFns kNeon = EntryPoints<kernels::VNeon, kernels::VNeon>::fns();
} // namespace eeball::cnn::detail
