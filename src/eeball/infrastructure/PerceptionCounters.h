#pragma once
// Running counters of the perception process, reported in every timing_t.
#include <array>
#include <cstdint>

#include "eeball/representations/ImageStatus.h"

namespace eeball::infrastructure
{
struct PerceptionCounters
{
  int64_t framesReceived = 0;   ///< messages that arrived on an image channel
  int64_t framesProcessed = 0;  ///< accepted and run through the module graph
  int64_t framesDropped = 0;    ///< dropped by the queue (processing too slow)
  int64_t frameIdJumps = 0;     ///< accepted frames whose id did not follow the previous one
  int64_t moduleErrors = 0;     ///< frames where a module threw (the frame is abandoned)
  std::array<int64_t, static_cast<std::size_t>(RejectReason::count)> rejected{};
  int64_t robotStatesReceived = 0;  ///< ROBOT_STATE messages (not frames: not in totalRejected)
  int64_t robotStatesRejected = 0;

  int64_t totalRejected() const
  {
    int64_t n = moduleErrors;
    for(int64_t c : rejected)
      n += c;
    return n;
  }
};
} // namespace eeball::infrastructure
