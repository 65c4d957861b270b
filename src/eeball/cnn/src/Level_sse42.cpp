// The sse42 level: the kernels of Kernels.h instantiated for this instruction set.
#include "LevelEntryPoints.h"

namespace eeball::cnn::detail
{
const LevelFns kSse42 = EntryPoints<kernels::VSse, kernels::VSse>::fns();
} // namespace eeball::cnn::detail
