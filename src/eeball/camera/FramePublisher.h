#pragma once
// Publishing image_t on CAMERA_TOP / CAMERA_BOTTOM with a frame id per camera that keeps rising
// across restarts (by default the first id is the number of 30 Hz periods since the epoch).
#include <cstdint>
#include <optional>

#include <lcm/lcm-cpp.hpp>

#include "eeball/camera/CameraStats.h"
#include "spl/image_t.hpp"

namespace eeball::camera
{
class FramePublisher
{
public:
  FramePublisher(lcm::LCM& lcm, std::optional<int64_t> firstFrameId);

  /// Sets m.frame_id, publishes on m.camera's channel, counts; returns the frame id used.
  int64_t publish(spl::image_t& m, CameraStats& stats);

  static const char* channel(int camera) { return camera == 0 ? "CAMERA_TOP" : "CAMERA_BOTTOM"; }

private:
  lcm::LCM& lcm_;
  int64_t nextId_[2];
};
} // namespace eeball::camera
