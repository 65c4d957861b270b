#pragma once
// Waiting on LCM while a camera run paces, waits for acknowledgements or for robot states; every
// wait ends early on SIGINT/SIGTERM (stopRequested()).
#include <algorithm>
#include <csignal>
#include <cstdint>

#include <lcm/lcm-cpp.hpp>

#include "eeball/framework/Stopwatch.h"

namespace eeball::camera
{
/// Set from the signal handler, read everywhere the run waits.
inline volatile std::sig_atomic_t& stopFlag()
{
  static volatile std::sig_atomic_t flag = 0;
  return flag;
}
inline bool stopRequested() { return stopFlag() != 0; }

/// Handles LCM messages until the deadline (wall µs), until done() holds or a stop is requested.
template<typename Done> void handleUntil(lcm::LCM& lcm, int64_t deadline, Done done)
{
  for(;;)
  {
    if(stopRequested() || done())
      return;
    const int64_t left = deadline - eeball::framework::wallMicros();
    if(left <= 0)
      return;
    lcm.handleTimeout(int(std::min<int64_t>((left + 999) / 1000, 50)));
  }
}

/// Handles the messages already received, without waiting.
inline void drain(lcm::LCM& lcm)
{
  while(lcm.handleTimeout(0) > 0)
  {
  }
}
} // namespace eeball::camera
