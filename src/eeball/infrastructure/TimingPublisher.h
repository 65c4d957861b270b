#pragma once
// Builds and publishes timing_t: per-module durations of one frame plus the
// process's counters.
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "eeball/infrastructure/PerceptionCounters.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/FrameTiming.h"
#include "spl/timing_t.hpp"

namespace eeball::infrastructure
{
struct FrameWork  ///< detector work of one frame
{
  int candidates = 0;
  int earlyExits = 0;
  int fullRuns = 0;
  int receiveToPublishUs = -1;  ///< image arrival (receive thread) -> percept published; -1: none published
};

spl::timing_t makeTiming(const std::string& process, int64_t frameId, CameraId camera, const FrameTiming& timing,
                         const PerceptionCounters& counters, const FrameWork& work);
} // namespace eeball::infrastructure
