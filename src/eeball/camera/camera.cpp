// The camera process: image_t on CAMERA_TOP / CAMERA_BOTTOM from a V4L2 device (the NAO V6's
// cameras), a folder of PNG/JPEG frames or a video file. docs/camera.md describes every option.
//
//   build/bin/camera --device /dev/video0 [--camera top|bottom] [--config FILE]
//   build/bin/camera --folder DIR [--rate HZ | --as-fast-as-possible] [--loop] [--pose-from-sidecar]
//   build/bin/camera --video FILE [--camera top|bottom] [--rate HZ] [--loop]
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sys/select.h>

#include "eeball/camera/CameraConfig.h"
#include "eeball/camera/FrameSources.h"
#include "eeball/camera/V4l2Capture.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/DataPaths.h"
#include "eeball/framework/Stopwatch.h"
#include "eeball/image/YuyvConversion.h"
#include "eeball/infrastructure/RawSubscription.h"
#include "eeball/infrastructure/RobotStateReceiver.h"
#include "eeball/kinematics/CameraCalibrationFile.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "eeball/kinematics/RobotStateBuffer.h"
#include "spl/image_t.hpp"
#include "spl/robot_state_t.hpp"
#include "spl/timing_t.hpp"

namespace
{
namespace cam = eeball::camera;
namespace k = eeball::kinematics;
using eeball::framework::wallMicros;

// exit codes (docs/camera.md)
constexpr int exitOk = 0;
constexpr int exitFailure = 1;      // LCM cannot be used
constexpr int exitUsage = 2;        // bad command line or config file
constexpr int exitDevice = 3;       // device missing, not a capture device, cannot deliver the format or a control
constexpr int exitUnreadable = 4;   // unreadable folder, frames.jsonl or video file; no frame at all

const char* kUsage =
    "usage: camera (--device PATH | --folder DIR | --video FILE) [options]\n"
    "Publishes image_t on CAMERA_TOP / CAMERA_BOTTOM (docs/camera.md).\n"
    "\n"
    "sources (exactly one):\n"
    "  --device PATH          a V4L2 capture device (/dev/video0; a NAO V6 has /dev/video-top and\n"
    "                         /dev/video-bottom): YUYV at [device] width x height (640x480 or 1280x960),\n"
    "                         [device] fps through mmap buffers, driver capture timestamps, the\n"
    "                         [controls] of the camera file; a device that stalls or disappears is\n"
    "                         reported, counted and reopened with backoff\n"
    "  --folder DIR           PNG/JPEG frames: DIR/frames.jsonl (one JSON object per frame: \"file\" and\n"
    "                         optionally camera, utime, fx, fy, cx, cy, rotation, translation,\n"
    "                         robot_state; what eeball-simulate --out writes) or else every *.png,\n"
    "                         *.jpg, *.jpeg in DIR in name order, each with an optional NAME.json of\n"
    "                         the same fields; an unreadable frame is skipped and counted\n"
    "  --video FILE           a video file (OpenCV videoio: AVI/MJPG, MP4, ...)\n"
    "\n"
    "options:\n"
    "  --camera top|bottom    the camera (channel, camera file); folder: only this camera's frames\n"
    "                         (default: every frame on its sidecar's camera, top without one)\n"
    "  --config FILE          the camera file (default <data root>/config/camera/<camera>.toml):\n"
    "                         [intrinsics] at a reference size, [device], [controls]\n"
    "  --size WxH             device: the capture size (overrides [device] width, height)\n"
    "  --fps N                device: frames per second (overrides [device] fps)\n"
    "  --accept-other-size    device: take the size the driver offers instead of failing\n"
    "  --rate HZ              folder, video: ticks per second (default 30; a tick publishes the\n"
    "                         frames of one instant, e.g. a top and a bottom image)\n"
    "  --as-fast-as-possible  folder, video: the next frame as soon as the subscriber has taken the\n"
    "                         previous one (its PERCEPTION_TIMING record), or after --ack-timeout-ms\n"
    "  --ack-channel NAME     the channel that acknowledges frames (default PERCEPTION_TIMING)\n"
    "  --ack-timeout-ms MS    (default 1000)\n"
    "  --loop                 folder, video: start again at the end\n"
    "  --count N              stop after N published frames\n"
    "  --format yuyv|mjpeg    folder, video: pixel format of image_t (default yuyv; a device always\n"
    "                         publishes yuyv)\n"
    "  --jpeg-quality Q       mjpeg: quality of re-encoded frames (default 95; JPEG files pass as they are)\n"
    "  --sidecar-utime        folder: utime from the sidecar (default: the time the frame is published)\n"
    "  --first-frame-id N     frame_id of the first frame per camera (default: 30 Hz periods since\n"
    "                         the epoch, so a restarted camera process continues above its old ids)\n"
    "  --url LCM_URL          (default udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608)\n"
    "  --json                 print a JSON summary line on stdout at the end\n"
    "  --quiet                no progress lines on stderr\n"
    "\n"
    "the pose in image_t (rotation, translation):\n"
    "  (default)              none, all zero: perception computes it from ROBOT_STATE\n"
    "  --pose-from-sidecar    folder: the frame's rotation and translation, or the pose of its\n"
    "                         robot_state (NAO V6 kinematics); a frame without either is skipped\n"
    "  --pose-from-robot-state  subscribe ROBOT_STATE and fill in each camera's pose at the capture\n"
    "                         time (two states interpolated); a frame without a usable state\n"
    "                         (missing, stale, invalid) is dropped and counted\n"
    "  --state-channel NAME   (default ROBOT_STATE)\n"
    "  --state-max-age-ms MS  (default 30) states further apart or older than this are stale\n"
    "  --state-wait-ms MS     (default 1000) before the first frame, wait up to this long for the\n"
    "                         first state (a state publisher started with the camera, a subscription\n"
    "                         that is still joining); 0: do not wait\n"
    "  --robot-calibration FILE  camera offsets (default <data root>/config/robot/calibration.toml)\n"
    "\n"
    "intrinsics: the camera file's, scaled to the frame size; a folder frame's own fx, fy, cx, cy win.\n"
    "exit codes: 0 done (end of the source, --count reached, SIGINT/SIGTERM); 1 LCM failure;\n"
    "  2 usage or config file error; 3 device missing, not a capture device, cannot deliver\n"
    "  YUYV at the size, or a control it lacks or refuses; 4 unreadable folder, frames.jsonl or\n"
    "  video, or no frames in it.\n";

volatile std::sig_atomic_t stopFlag = 0;
void onSignal(int) { stopFlag = 1; }
bool stopped() { return stopFlag != 0; }

[[noreturn]] void usageError(const std::string& msg)
{
  std::fprintf(stderr, "camera: %s\n(camera --help lists the options)\n", msg.c_str());
  std::exit(exitUsage);
}

struct Args
{
  std::string device, folder, video;
  std::optional<int> camera;
  std::string config;
  int width = 0, height = 0, fps = 0;
  bool acceptOtherSize = false;
  double rate = 30;
  bool fast = false;
  std::string ackChannel = "PERCEPTION_TIMING";
  int ackTimeoutMs = 1000;
  bool loop = false;
  int64_t count = -1;
  bool mjpeg = false;
  int jpegQuality = 95;
  bool sidecarUtime = false;
  std::optional<int64_t> firstFrameId;
  std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";
  bool json = false, quiet = false;
  bool poseFromSidecar = false, poseFromState = false;
  std::string stateChannel = "ROBOT_STATE";
  int stateMaxAgeMs = 30;
  int stateWaitMs = 1000;
  std::string robotCalibration;
};

int64_t toInt(const std::string& opt, const std::string& v, int64_t lo, int64_t hi)
{
  char* end = nullptr;
  errno = 0;
  const long long r = std::strtoll(v.c_str(), &end, 10);
  if(v.empty() || *end || errno || r < lo || r > hi)
    usageError(opt + " needs an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'");
  return r;
}

Args parseArgs(int argc, char** argv)
{
  Args a;
  for(int i = 1; i < argc; ++i)
  {
    const std::string o = argv[i];
    auto value = [&]() -> std::string {
      if(i + 1 >= argc)
        usageError(o + " needs a value");
      return argv[++i];
    };
    if(o == "-h" || o == "--help")
    {
      std::printf("%s", kUsage);
      std::exit(exitOk);
    }
    else if(o == "--device")
      a.device = value();
    else if(o == "--folder")
      a.folder = value();
    else if(o == "--video")
      a.video = value();
    else if(o == "--camera")
    {
      const std::string v = value();
      if(v == "top")
        a.camera = 0;
      else if(v == "bottom")
        a.camera = 1;
      else
        usageError("--camera must be top or bottom, got '" + v + "'");
    }
    else if(o == "--config")
      a.config = value();
    else if(o == "--size")
    {
      const std::string v = value();
      int w = 0, h = 0;
      char x = 0, rest = 0;
      if(std::sscanf(v.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w < 2 || h < 1 ||
         w > 8192 || h > 8192 || w % 2)
        usageError("--size must be WIDTHxHEIGHT with an even width (640x480, 1280x960), got '" + v + "'");
      a.width = w;
      a.height = h;
    }
    else if(o == "--fps")
      a.fps = int(toInt(o, value(), 1, 240));
    else if(o == "--accept-other-size")
      a.acceptOtherSize = true;
    else if(o == "--rate")
    {
      const std::string v = value();
      char* end = nullptr;
      a.rate = std::strtod(v.c_str(), &end);
      if(v.empty() || *end || !std::isfinite(a.rate) || a.rate <= 0 || a.rate > 10000)
        usageError("--rate needs frames per second in (0, 10000], got '" + v + "'");
    }
    else if(o == "--as-fast-as-possible")
      a.fast = true;
    else if(o == "--ack-channel")
      a.ackChannel = value();
    else if(o == "--ack-timeout-ms")
      a.ackTimeoutMs = int(toInt(o, value(), 1, 600000));
    else if(o == "--loop")
      a.loop = true;
    else if(o == "--count")
      a.count = toInt(o, value(), 1, INT64_MAX);
    else if(o == "--format")
    {
      const std::string v = value();
      if(v == "yuyv")
        a.mjpeg = false;
      else if(v == "mjpeg")
        a.mjpeg = true;
      else
        usageError("--format must be yuyv or mjpeg, got '" + v + "'");
    }
    else if(o == "--jpeg-quality")
      a.jpegQuality = int(toInt(o, value(), 1, 100));
    else if(o == "--sidecar-utime")
      a.sidecarUtime = true;
    else if(o == "--first-frame-id")
      a.firstFrameId = toInt(o, value(), 0, INT64_MAX / 2);
    else if(o == "--url")
      a.url = value();
    else if(o == "--json")
      a.json = true;
    else if(o == "--quiet")
      a.quiet = true;
    else if(o == "--pose-from-sidecar")
      a.poseFromSidecar = true;
    else if(o == "--pose-from-robot-state")
      a.poseFromState = true;
    else if(o == "--state-channel")
      a.stateChannel = value();
    else if(o == "--state-max-age-ms")
      a.stateMaxAgeMs = int(toInt(o, value(), 1, 10000));
    else if(o == "--state-wait-ms")
      a.stateWaitMs = int(toInt(o, value(), 0, 60000));
    else if(o == "--robot-calibration")
      a.robotCalibration = value();
    else
      usageError("unknown argument '" + o + "'");
  }
  const int sources = int(!a.device.empty()) + int(!a.folder.empty()) + int(!a.video.empty());
  if(sources != 1)
    usageError(sources ? "give only one of --device, --folder, --video" : "no source: give --device, --folder or --video");
  if(a.poseFromSidecar && a.poseFromState)
    usageError("--pose-from-sidecar and --pose-from-robot-state exclude each other");
  if(a.poseFromSidecar && a.folder.empty())
    usageError("--pose-from-sidecar needs --folder (only a folder's frames have sidecars)");
  if(a.sidecarUtime && a.folder.empty())
    usageError("--sidecar-utime needs --folder");
  if(!a.device.empty() && (a.mjpeg || a.loop || a.fast))
    usageError("--format mjpeg, --loop and --as-fast-as-possible are for --folder and --video");
  if(a.device.empty() && (a.width || a.fps || a.acceptOtherSize))
    usageError("--size, --fps and --accept-other-size are for --device");
  return a;
}

struct Stats
{
  int64_t published[2] = {0, 0};
  int64_t skipped = 0;          ///< unreadable frames (folder, video)
  int64_t otherCamera = 0;      ///< folder frames of the other camera (--camera)
  int64_t noSidecarPose = 0;    ///< --pose-from-sidecar without a pose in the sidecar
  std::map<std::string, int64_t> stateRejects;  ///< --pose-from-robot-state: state_missing, ...
  int64_t unacknowledged = 0;   ///< --as-fast-as-possible: no ack within the timeout
  int64_t loops = 0;
  int64_t robotStates = 0, robotStatesRejected = 0;
  int64_t total() const { return published[0] + published[1]; }
};

class Publisher
{
public:
  Publisher(const Args& args, lcm::LCM& lcm) : a_(args), lcm_(lcm)
  {
    const int64_t first = a_.firstFrameId ? *a_.firstFrameId : wallMicros() / 33333;
    nextId_[0] = nextId_[1] = first;
  }

  /// Sets the frame id, publishes; returns the frame id used.
  int64_t publish(spl::image_t& m, Stats& stats)
  {
    m.frame_id = nextId_[m.camera]++;
    const char* channel = m.camera == 0 ? "CAMERA_TOP" : "CAMERA_BOTTOM";
    if(lcm_.publish(channel, &m) != 0)
      std::fprintf(stderr, "camera: publishing on %s failed\n", channel);
    ++stats.published[m.camera];
    return m.frame_id;
  }

private:
  const Args& a_;
  lcm::LCM& lcm_;
  int64_t nextId_[2];
};

/// Handles LCM messages until the deadline (wall µs) or until done() holds.
template<typename Done> void handleUntil(lcm::LCM& lcm, int64_t deadline, Done done)
{
  for(;;)
  {
    if(stopped() || done())
      return;
    const int64_t left = deadline - wallMicros();
    if(left <= 0)
      return;
    lcm.handleTimeout(int(std::min<int64_t>((left + 999) / 1000, 50)));
  }
}

void drain(lcm::LCM& lcm)
{
  while(lcm.handleTimeout(0) > 0)
  {
  }
}

void fillIntrinsics(spl::image_t& m, const cam::Intrinsics& ref)
{
  const cam::Intrinsics i = ref.scaledTo(m.width, m.height);
  m.fx = i.fx;
  m.fy = i.fy;
  m.cx = i.cx;
  m.cy = i.cy;
}

void setPose(spl::image_t& m, const Eigen::Isometry3d& pose)
{
  const Eigen::Matrix3d r = pose.rotation();
  for(int row = 0; row < 3; ++row)
    for(int col = 0; col < 3; ++col)
      m.rotation[row * 3 + col] = r(row, col);
  for(int i = 0; i < 3; ++i)
    m.translation[i] = pose.translation()[i];
}

void clearPose(spl::image_t& m)
{
  std::fill(std::begin(m.rotation), std::end(m.rotation), 0.0);
  std::fill(std::begin(m.translation), std::end(m.translation), 0.0);
}

/// --pose-from-robot-state: ROBOT_STATE in, the pose of a capture time out.
class StatePose
{
public:
  StatePose(const Args& a, lcm::LCM& lcm, Stats& stats)
    : lcm_(lcm), stats_(stats), buffer_(int64_t(a.stateMaxAgeMs) * 1000, 512), maxAgeUs_(int64_t(a.stateMaxAgeMs) * 1000),
      subs_(lcm)
  {
    if(!subs_.subscribe(a.stateChannel, [this](const uint8_t* data, std::size_t size, const char*) { onState(data, size); }))
      throw std::runtime_error("cannot subscribe to " + a.stateChannel);
  }
  void setCalibration(const k::CameraCalibration& c) { calibration_ = c; }

  /// Before the first frame: a camera started together with its state publisher would otherwise drop
  /// its first frames as state_missing while the first states are still on their way.
  /// false: none came within the time (the frames are then dropped and counted as usual).
  bool waitForFirstState(int ms)
  {
    handleUntil(lcm_, wallMicros() + int64_t(ms) * 1000, [&] { return !buffer_.empty(); });
    return !buffer_.empty();
  }

  /// false: no usable state (counted by reason)
  bool pose(int64_t utime, int camera, Eigen::Isometry3d& out)
  {
    drain(lcm_);
    // a frame is dequeued shortly after its capture: give the state after its capture time up to
    // the age limit to arrive, so that the pose is interpolated rather than held
    if(newest_ < utime)
      handleUntil(lcm_, wallMicros() + std::min<int64_t>(maxAgeUs_, 20000), [&] { return newest_ >= utime; });
    k::RobotState s;
    const auto r = buffer_.at(utime, s);
    if(r != k::RobotStateBuffer::Result::ok)
    {
      ++stats_.stateRejects[k::RobotStateBuffer::name(r)];
      return false;
    }
    out = k::cameraToGround(s, camera == 0 ? k::Camera::top : k::Camera::bottom, k::NaoDimensions{}, calibration_);
    if(!out.matrix().allFinite())
    {
      ++stats_.stateRejects["state_invalid"];
      return false;
    }
    return true;
  }

private:
  void onState(const uint8_t* data, std::size_t size)
  {
    ++stats_.robotStates;
    spl::robot_state_t msg;
    std::string detail;
    if(!eeball::infrastructure::RobotStateReceiver::decode(data, size, msg, detail))
    {
      ++stats_.robotStatesRejected;
      return;
    }
    k::RobotState s = eeball::infrastructure::RobotStateReceiver::toRobotState(msg);
    if(!buffer_.empty() && s.utime + 1000000 < newest_)
      buffer_.clear();  // a publisher restart (its clock went back by more than a second)
    if(!buffer_.push(s))
      ++stats_.robotStatesRejected;
    else
      newest_ = s.utime;
  }

  lcm::LCM& lcm_;
  Stats& stats_;
  struct Buffer : k::RobotStateBuffer
  {
    using k::RobotStateBuffer::RobotStateBuffer;
    bool empty() const { return size() == 0; }
  } buffer_;
  int64_t maxAgeUs_;
  int64_t newest_ = INT64_MIN;
  k::CameraCalibration calibration_;
  eeball::infrastructure::RawSubscriptions subs_;
};

/// --as-fast-as-possible: the newest frame id per camera the subscriber has acknowledged.
class Acks
{
public:
  Acks(lcm::LCM& lcm, const std::string& channel) : subs_(lcm)
  {
    if(!subs_.subscribe(channel, [this](const uint8_t* data, std::size_t size, const char*) {
         spl::timing_t t{};
         if(t.decode(data, 0, int(size)) == int(size) && t.camera >= 0 && t.camera <= 1)
           acked_[t.camera] = std::max(acked_[t.camera], t.frame_id);
       }))
      throw std::runtime_error("cannot subscribe to " + channel);
  }
  bool acked(int camera, int64_t frameId) const { return acked_[camera] >= frameId; }

private:
  eeball::infrastructure::RawSubscriptions subs_;
  int64_t acked_[2] = {INT64_MIN, INT64_MIN};
};

void printSummary(const Args& a, const Stats& s, const cam::V4l2Source::Counters* dev)
{
  int64_t rejects = 0;
  std::string reasons, reasonsJson;
  for(const auto& [r, n] : s.stateRejects)
  {
    rejects += n;
    reasons += " " + r + "=" + std::to_string(n);
    reasonsJson += std::string(reasonsJson.empty() ? "" : ", ") + "\"" + r + "\": " + std::to_string(n);
  }
  if(!a.quiet)
  {
    std::fprintf(stderr, "camera: published %lld frames (top %lld, bottom %lld), skipped %lld unreadable",
                 (long long)s.total(), (long long)s.published[0], (long long)s.published[1], (long long)s.skipped);
    if(a.poseFromSidecar)
      std::fprintf(stderr, ", %lld without a sidecar pose", (long long)s.noSidecarPose);
    if(a.poseFromState)
      std::fprintf(stderr, ", %lld dropped without a robot state (%s )", (long long)rejects, reasons.c_str());
    if(a.fast)
      std::fprintf(stderr, ", %lld unacknowledged", (long long)s.unacknowledged);
    if(dev)
      std::fprintf(stderr, "; device: %lld stalls, %lld losses, %lld corrupt, %lld reopens (%lld failed attempts)",
                   (long long)dev->stalls, (long long)dev->losses, (long long)dev->corrupt, (long long)dev->reopens,
                   (long long)dev->reopenFailures);
    std::fprintf(stderr, "\n");
  }
  if(a.json)
  {
    std::printf("{\"published\": %lld, \"published_top\": %lld, \"published_bottom\": %lld, \"skipped\": %lld, "
                "\"other_camera\": %lld, \"no_sidecar_pose\": %lld, \"state_rejects\": {%s}, \"robot_states\": %lld, "
                "\"robot_states_rejected\": %lld, \"unacknowledged\": %lld, \"loops\": %lld",
                (long long)s.total(), (long long)s.published[0], (long long)s.published[1], (long long)s.skipped,
                (long long)s.otherCamera, (long long)s.noSidecarPose, reasonsJson.c_str(), (long long)s.robotStates,
                (long long)s.robotStatesRejected, (long long)s.unacknowledged, (long long)s.loops);
    if(dev)
      std::printf(", \"device\": {\"frames\": %lld, \"stalls\": %lld, \"losses\": %lld, \"corrupt\": %lld, \"reopens\": %lld, "
                  "\"reopen_failures\": %lld}",
                  (long long)dev->frames, (long long)dev->stalls, (long long)dev->losses, (long long)dev->corrupt,
                  (long long)dev->reopens, (long long)dev->reopenFailures);
    std::printf("}\n");
    std::fflush(stdout);
  }
}

std::string defaultConfigFor(int camera)
{
  return eeball::framework::dataPath(camera == 1 ? "config/camera/bottom.toml" : "config/camera/top.toml");
}

/// The camera files of both cameras (a folder may hold both); only those needed are read.
class ConfigSet
{
public:
  explicit ConfigSet(const Args& a) : a_(a) {}
  const cam::CameraConfig& get(int camera)
  {
    auto it = loaded_.find(camera);
    if(it != loaded_.end())
      return it->second;
    // --config names the file of --camera (or of the only camera in use)
    const std::string file = !a_.config.empty() && (!a_.camera || *a_.camera == camera) ? a_.config : defaultConfigFor(camera);
    return loaded_.emplace(camera, cam::loadCameraConfig(file)).first->second;
  }

private:
  const Args& a_;
  std::map<int, cam::CameraConfig> loaded_;
};

int runDevice(const Args& a, lcm::LCM& lcm, Publisher& pub, Stats& stats, ConfigSet& configs, StatePose* statePose)
{
  const int camera = a.camera.value_or(0);
  const cam::CameraConfig& cfg = configs.get(camera);
  cam::V4l2Settings s = cfg.device;
  s.path = a.device;
  if(a.width)
  {
    s.width = a.width;
    s.height = a.height;
  }
  if(a.fps)
    s.fps = a.fps;
  s.acceptOtherSize = s.acceptOtherSize || a.acceptOtherSize;
  cam::SystemV4l2Device sys;
  cam::V4l2Source source(sys, s, [](const std::string& msg) { std::fprintf(stderr, "camera: %s\n", msg.c_str()); });
  try
  {
    source.start();
  }
  catch(const cam::V4l2Error& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return exitDevice;
  }
  const cam::V4l2Capture& c = source.capture();
  if(!a.quiet)
    std::fprintf(stderr, "camera: %s '%s' (%s): YUYV %dx%d, %s fps, %zu buffers -> %s\n", a.device.c_str(),
                 c.card().c_str(), c.driver().c_str(), c.width(), c.height(),
                 c.fps() > 0 ? std::to_string(c.fps()).c_str() : "driver default", c.bufferCount(),
                 camera == 0 ? "CAMERA_TOP" : "CAMERA_BOTTOM");
  cam::V4l2Frame f;
  spl::image_t m{};
  while((a.count < 0 || stats.total() < a.count) && source.next(f, stopped))
  {
    m.utime = f.utime;
    m.camera = int8_t(camera);
    m.width = f.width;
    m.height = f.height;
    m.row_stride = f.stride;
    m.pixel_format = spl::image_t::FORMAT_YUYV;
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
  return exitOk;
}

int runRecorded(const Args& a, lcm::LCM& lcm, Publisher& pub, Stats& stats, ConfigSet& configs, StatePose* statePose,
                k::CameraCalibration calibration)
{
  std::unique_ptr<cam::FrameSource> source;
  try
  {
    source = a.folder.empty() ? cam::openVideo(a.video) : cam::openFolder(a.folder);
  }
  catch(const cam::SourceError& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return exitUnreadable;
  }
  if(!a.quiet)
    std::fprintf(stderr, "camera: %s, %s\n", source->describe().c_str(),
                 a.fast ? ("as fast as " + a.ackChannel + " acknowledges").c_str()
                        : (std::to_string(a.rate) + " ticks/s").c_str());
  std::optional<Acks> acks;
  if(a.fast)
    acks.emplace(lcm, a.ackChannel);
  const int64_t period = int64_t(std::llround(1e6 / a.rate));
  int64_t deadline = wallMicros();
  std::string lastGroup;
  bool first = true, anyFrame = false;
  cam::SourceFrame f;
  spl::image_t m{};
  cv::Mat yuyv;
  while(!stopped() && (a.count < 0 || stats.total() < a.count))
  {
    std::string why;
    const cam::FrameSource::Next n = source->next(f, why);
    if(n == cam::FrameSource::Next::end)
    {
      if(!a.loop || !anyFrame)
        break;
      source->rewind();
      ++stats.loops;
      lastGroup.clear();
      continue;
    }
    if(n == cam::FrameSource::Next::skipped)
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
        if(stopped())
          break;
      }
      first = false;
    }
    lastGroup = f.group;
    anyFrame = true;

    m.camera = int8_t(camera);
    m.width = f.bgr.cols;
    m.height = f.bgr.rows;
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
        return exitUsage;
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
      if(!acks->acked(camera, id) && !stopped())
        ++stats.unacknowledged;
    }
    else
      drain(lcm);
  }
  printSummary(a, stats, nullptr);
  return exitOk;
}
} // namespace

int main(int argc, char** argv)
{
  const Args a = parseArgs(argc, argv);
  ConfigSet configs(a);
  k::CameraCalibration calibration;
  try
  {
    // every file the run needs is read before anything is published
    if(!a.device.empty() || !a.video.empty() || a.camera)
      configs.get(a.camera.value_or(0));
    if(a.poseFromState || a.poseFromSidecar)
    {
      const std::string file = !a.robotCalibration.empty() ? a.robotCalibration
                                                           : eeball::framework::dataPath("config/robot/calibration.toml");
      calibration = k::loadCameraCalibration(file);
    }
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return exitUsage;
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  lcm::LCM lcm(a.url);
  if(!lcm.good())
  {
    std::fprintf(stderr, "camera: cannot open LCM at %s\n", a.url.c_str());
    return exitFailure;
  }
  Stats stats;
  Publisher pub(a, lcm);
  std::optional<StatePose> statePose;
  try
  {
    if(a.poseFromState)
    {
      statePose.emplace(a, lcm, stats);
      statePose->setCalibration(calibration);
      if(a.stateWaitMs > 0 && !statePose->waitForFirstState(a.stateWaitMs) && !a.quiet)
        std::fprintf(stderr, "camera: no %s within %d ms; frames are dropped until one comes\n", a.stateChannel.c_str(),
                     a.stateWaitMs);
    }
    if(!a.device.empty())
      return runDevice(a, lcm, pub, stats, configs, statePose ? &*statePose : nullptr);
    return runRecorded(a, lcm, pub, stats, configs, statePose ? &*statePose : nullptr, calibration);
  }
  catch(const eeball::framework::ConfigError& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return exitUsage;
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return exitFailure;
  }
}
