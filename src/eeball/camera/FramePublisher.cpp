#include "eeball/camera/FramePublisher.h"

#include <cstdio>

#include "eeball/framework/Stopwatch.h"

namespace eeball::camera
{
FramePublisher::FramePublisher(lcm::LCM& lcm, std::optional<int64_t> firstFrameId) : lcm_(lcm)
{
  const int64_t first = firstFrameId ? *firstFrameId : eeball::framework::wallMicros() / 33333;
  nextId_[0] = nextId_[1] = first;
}

int64_t FramePublisher::publish(spl::image_t& m, CameraStats& stats)
{
  m.frame_id = nextId_[m.camera]++;
  const char* ch = channel(m.camera);
  if(lcm_.publish(ch, &m) != 0)
    std::fprintf(stderr, "camera: publishing on %s failed\n", ch);
  ++stats.published[m.camera];
  return m.frame_id;
}
} // namespace eeball::camera
