#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "eeball/camera/CameraRuns.h"
#include "eeball/camera/FrameAcks.h"
#include "eeball/camera/FrameSources.h"
#include "eeball/camera/ImageFields.h"
#include "eeball/camera/LcmWait.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/Stopwatch.h"
#include "eeball/image/Nv12Conversion.h"
#include "eeball/image/YuyvConversion.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "spl/image_t.hpp"

namespace eeball::camera
{
namespace k = eeball::kinematics;
using eeball::framework::wallMicros;

int runRecorded(const CameraOptions& a, lcm::LCM& lcm, FramePublisher& pub, CameraStats& stats, CameraConfigSet& configs, StatePose* statePose,
                const k::CameraCalibration& calibration)
{
  std::unique_ptr<FrameSource> source;
  try
  {
    source = a.folder.empty() ? openVideo(a.video) : openFolder(a.folder);
  }
  catch(const SourceError& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return exit_code::unreadable;
  }
  if(!a.quiet)
    std::fprintf(stderr, "camera: %s, %s\n", source->describe().c_str(),
                 a.fast ? ("as fast as " + a.ackChannel + " acknowledges").c_str()
                        : (std::to_string(a.rate) + " ticks/s").c_str());
  std::optional<FrameAcks> acks;
  if(a.fast)
    acks.emplace(lcm, a.ackChannel);
  const int64_t period = int64_t(std::llround(1e6 / a.rate));
  int64_t deadline = wallMicros();
  std::string lastGroup;
  bool first = true, anyFrame = false;
  SourceFrame f;
  spl::image_t m{};
  cv::Mat yuyv;
  Nv12Planes nv12;
  while(!stopRequested() && (a.count < 0 || stats.total() < a.count))
  {
    std::string why;
    const FrameSource::Next n = source->next(f, why);
    if(n == FrameSource::Next::end)
    {
      if(!a.loop || !anyFrame)
        break;
      source->rewind();
      ++stats.loops;
      lastGroup.clear();
      continue;
    }
    if(n == FrameSource::Next::skipped)
    {
      ++stats.skipped;
      std::fprintf(stderr, "camera: skipped %s (%lld skipped so far)\n", why.c_str(), (long long)stats.skipped);
      continue;
    }
    const int camera = f.sidecar.camera.value_or(a.camera.value_or(0));
    if(a.camera && camera != *a.camera)
    {
      ++stats.otherCamera;
      continue;
    }
    // the pose
    clearPose(m);
    if(a.poseFromSidecar)
    {
      if(f.sidecar.hasPose)
      {
        std::copy(std::begin(f.sidecar.rotation), std::end(f.sidecar.rotation), m.rotation);
        std::copy(std::begin(f.sidecar.translation), std::end(f.sidecar.translation), m.translation);
      }
      else if(f.sidecar.robotState)
        setPose(m, k::cameraToGround(*f.sidecar.robotState, camera == 0 ? k::Camera::top : k::Camera::bottom,
                                     k::NaoDimensions{}, calibration));
      else
      {
        ++stats.noSidecarPose;
        std::fprintf(stderr, "camera: skipped %s: no pose or robot_state in its sidecar\n", f.name.c_str());
        continue;
      }
    }
    // pacing: one period per tick (the frames of one instant go out together)
    if(!a.fast && f.group != lastGroup)
    {
      if(!first)
      {
        deadline += period;
        const int64_t now = wallMicros();
        if(deadline < now - period)
          deadline = now;  // fell behind (slow decoding): do not burst to catch up
        handleUntil(lcm, deadline, [] { return false; });
        if(stopRequested())
          break;
      }
      first = false;
    }
    lastGroup = f.group;
    anyFrame = true;

    m.camera = int8_t(camera);
    m.width = f.bgr.cols;
    m.height = a.nv12 ? f.bgr.rows & ~1 : f.bgr.rows;  // NV12: whole 2 x 2 blocks (an odd last row is cut)
    m.utime = a.sidecarUtime && f.sidecar.utime ? *f.sidecar.utime : wallMicros();
    if(f.sidecar.hasIntrinsics)
    {
      m.fx = f.sidecar.fx;
      m.fy = f.sidecar.fy;
      m.cx = f.sidecar.cx;
      m.cy = f.sidecar.cy;
    }
    else
    {
      try
      {
        fillIntrinsics(m, configs.get(camera).intrinsics);
      }
      catch(const eeball::framework::ConfigError& e)
      {
        std::fprintf(stderr, "camera: %s\n", e.what());
        return exit_code::usage;
      }
    }
    if(statePose)
    {
      Eigen::Isometry3d pose;
      if(!statePose->pose(m.utime, camera, pose))
        continue;
      setPose(m, pose);
    }
    if(a.mjpeg)
    {
      m.pixel_format = spl::image_t::FORMAT_MJPEG;
      m.row_stride = 0;
      if(!f.jpeg.empty())
        m.data.swap(f.jpeg);
      else
        cv::imencode(".jpg", f.bgr, m.data, {cv::IMWRITE_JPEG_QUALITY, a.jpegQuality});
    }
    else if(a.nv12)
    {
      bgrToNv12(f.bgr.rowRange(0, m.height), nv12);
      packNv12(nv12, m.data);
      m.pixel_format = spl::image_t::FORMAT_NV12;
      m.row_stride = m.width;
    }
    else
    {
      eeball::bgrToYuyv(f.bgr, yuyv);
      m.pixel_format = spl::image_t::FORMAT_YUYV;
      m.row_stride = m.width * 2;
      const uint8_t* p = yuyv.ptr<uint8_t>(0);
      m.data.assign(p, p + std::size_t(m.row_stride) * std::size_t(m.height));
    }
    m.size = int32_t(m.data.size());
    const int64_t id = pub.publish(m, stats);
    if(acks)
    {
      handleUntil(lcm, wallMicros() + int64_t(a.ackTimeoutMs) * 1000, [&] { return acks->acked(camera, id); });
      if(!acks->acked(camera, id) && !stopRequested())
        ++stats.unacknowledged;
    }
    else
      drain(lcm);
  }
  printSummary(a, stats, nullptr);
  return exit_code::ok;
}
} // namespace eeball::camera
