#pragma once
// --as-fast-as-possible: the newest frame id per camera the subscriber has acknowledged on its
// timing channel (timing_t, PERCEPTION_TIMING by default).
#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "eeball/infrastructure/RawSubscription.h"

namespace eeball::camera
{
class FrameAcks
{
public:
  /// Subscribes to channel; throws std::runtime_error when LCM refuses.
  FrameAcks(lcm::LCM& lcm, const std::string& channel);
  bool acked(int camera, int64_t frameId) const { return acked_[camera] >= frameId; }

private:
  eeball::infrastructure::RawSubscriptions subs_;
  int64_t acked_[2] = {INT64_MIN, INT64_MIN};
};
} // namespace eeball::camera
