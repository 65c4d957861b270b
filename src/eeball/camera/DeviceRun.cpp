#include <cstdio>
#include <string>

#include "eeball/camera/CameraRuns.h"
#include "eeball/camera/ImageFields.h"
#include "eeball/camera/LcmWait.h"
#include "eeball/camera/V4l2Capture.h"
#include "eeball/camera/V4l2Device.h"
#include "spl/image_t.hpp"

namespace eeball::camera
{
int runDevice(const CameraOptions& a, lcm::LCM& lcm, FramePublisher& pub, CameraStats& stats, CameraConfigSet& configs, StatePose* statePose)
{
  const int camera = a.camera.value_or(0);
  const CameraConfig& cfg = configs.get(camera);
  V4l2Settings s = cfg.device;
  s.path = a.device;
  if(a.width)
  {
    s.width = a.width;
    s.height = a.height;
  }
  if(a.fps)
    s.fps = a.fps;
  s.acceptOtherSize = s.acceptOtherSize || a.acceptOtherSize;
  s.preferNv12 = a.nv12;
  SystemV4l2Device sys;
  V4l2Source source(sys, s, [](const std::string& msg) { std::fprintf(stderr, "camera: %s\n", msg.c_str()); });
  try
  {
    source.start();
  }
  catch(const V4l2Error& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return exit_code::device;
  }
  const V4l2Capture& c = source.capture();
  if(!a.quiet)
    std::fprintf(stderr, "camera: %s '%s' (%s): %s %dx%d, %s fps, %zu buffers -> %s\n", a.device.c_str(),
                 c.card().c_str(), c.driver().c_str(), c.nv12() ? "NV12" : "YUYV", c.width(), c.height(),
                 c.fps() > 0 ? std::to_string(c.fps()).c_str() : "driver default", c.bufferCount(),
                 FramePublisher::channel(camera));
  V4l2Frame f;
  spl::image_t m{};
  while((a.count < 0 || stats.total() < a.count) && source.next(f, stopRequested))
  {
    m.utime = f.utime;
    m.camera = int8_t(camera);
    m.width = f.width;
    m.height = f.height;
    m.row_stride = f.stride;
    m.pixel_format = f.nv12 ? spl::image_t::FORMAT_NV12 : spl::image_t::FORMAT_YUYV;
    fillIntrinsics(m, cfg.intrinsics);
    clearPose(m);
    if(statePose)
    {
      Eigen::Isometry3d pose;
      if(!statePose->pose(m.utime, camera, pose))
        continue;
      setPose(m, pose);
    }
    m.data.swap(f.data);
    m.size = int32_t(m.data.size());
    pub.publish(m, stats);
    m.data.swap(f.data);  // keep the buffer's capacity for the next frame
    drain(lcm);
  }
  printSummary(a, stats, &source.counters());
  return exit_code::ok;
}
} // namespace eeball::camera
