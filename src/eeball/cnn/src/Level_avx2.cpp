// The avx2 level: the kernels of Kernels.h instantiated for this instruction set.
#include "LevelEntryPoints.h"

namespace eeball::cnn::detail
{
const LevelFns kAvx2 = EntryPoints<kernels::VAvx, kernels::VSseFma>::fns();
} // namespace eeball::cnn::detail
