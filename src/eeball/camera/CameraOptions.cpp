#include "eeball/camera/CameraOptions.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace eeball::camera
{
namespace
{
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


[[noreturn]] void usageError(const std::string& msg) { throw UsageError(msg); }

int64_t toInt(const std::string& opt, const std::string& v, int64_t lo, int64_t hi)
{
  char* end = nullptr;
  errno = 0;
  const long long r = std::strtoll(v.c_str(), &end, 10);
  if(v.empty() || *end || errno || r < lo || r > hi)
    usageError(opt + " needs an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'");
  return r;
}


} // namespace

CameraOptions parseCameraOptions(int argc, const char* const* argv)
{
  CameraOptions a;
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
      a.help = true;  // printed by the caller; the rest of the line is not checked
      return a;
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

const char* cameraUsage() { return kUsage; }
} // namespace eeball::camera
