#include "eeball/camera/CameraOptions.h"

#include <cstdio>
#include <string>

#include "eeball/commandline/CommandLine.h"
#include "eeball/framework/Config.h"

namespace eeball::camera
{
namespace
{
namespace cl = eeball::commandline;

const char* kDescription = "Publishes image_t on CAMERA_TOP / CAMERA_BOTTOM (docs/camera.md).";

const char* kFooter =
    "the pose in image_t (rotation, translation): none by default, all zero: perception computes it\n"
    "  from ROBOT_STATE; --pose-from-sidecar or --pose-from-robot-state fill it in.\n"
    "intrinsics: the camera file's, scaled to the frame size; a folder frame's own fx, fy, cx, cy win.\n"
    "exit codes: 0 done (end of the source, --count reached, SIGINT/SIGTERM); 1 LCM failure;\n"
    "  2 usage or config file error; 3 device missing, not a capture device, cannot deliver\n"
    "  YUYV at the size, or a control it lacks or refuses; 4 unreadable folder, frames.jsonl or\n"
    "  video, or no frames in it.";

/// The command line of the camera process, bound to the fields of `a`.
struct Line
{
  cl::CommandLine cmd{"camera", kDescription, "(--device PATH | --folder DIR | --video FILE) [options]"};
  std::string camera, size, format;
  int64_t firstFrameId = 0;
  CLI::Option* firstFrameIdOption = nullptr;

  explicit Line(CameraOptions& a)
  {
    CLI::App& app = cmd.app();
    app.footer(kFooter);
    const std::string src = "sources (exactly one)";
    app.add_option("--device", a.device,
                   "a V4L2 capture device (/dev/video0; a NAO V6 has /dev/video-top and /dev/video-bottom): "
                   "YUYV at [device] width x height (640x480 or 1280x960), [device] fps through mmap buffers, "
                   "driver capture timestamps, the [controls] of the camera file; a device that stalls or "
                   "disappears is reported, counted and reopened with backoff")
        ->group(src)->type_name("PATH");
    app.add_option("--folder", a.folder,
                   "PNG/JPEG frames: DIR/frames.jsonl (one JSON object per frame: \"file\" and optionally camera, "
                   "utime, fx, fy, cx, cy, rotation, translation, robot_state; what eeball-simulate --out writes) "
                   "or else every *.png, *.jpg, *.jpeg in DIR in name order, each with an optional NAME.json of "
                   "the same fields; an unreadable frame is skipped and counted")
        ->group(src)->type_name("DIR");
    app.add_option("--video", a.video, "a video file (OpenCV videoio: AVI/MJPG, MP4, ...)")->group(src)->type_name("FILE");

    const std::string opt = "options";
    app.add_option("--camera", camera,
                   "the camera (channel, camera file); folder: only this camera's frames (default: every frame on "
                   "its sidecar's camera, top without one)")
        ->group(opt)->check(cl::oneOf({"top", "bottom"}));
    app.add_option("--config", a.config,
                   "the camera file (default <data root>/config/camera/<camera>.toml): [intrinsics] at a reference "
                   "size, [device], [controls]")
        ->group(opt)->type_name("FILE");
    app.add_option("--size", size, "device: the capture size (overrides [device] width, height)")
        ->group(opt)->type_name("WxH");
    app.add_option("--fps", a.fps, "device: frames per second (overrides [device] fps)")
        ->group(opt)->check(cl::integerIn(1, 240))->type_name("N");
    app.add_flag("--accept-other-size", a.acceptOtherSize, "device: take the size the driver offers instead of failing")
        ->group(opt);
    app.add_option("--rate", a.rate,
                   "folder, video: ticks per second (default 30; a tick publishes the frames of one instant, e.g. "
                   "a top and a bottom image)")
        ->group(opt)->check(cl::numberIn(0, 10000, true))->type_name("HZ");
    app.add_flag("--as-fast-as-possible", a.fast,
                 "folder, video: the next frame as soon as the subscriber has taken the previous one (its "
                 "PERCEPTION_TIMING record), or after --ack-timeout-ms")
        ->group(opt);
    app.add_option("--ack-channel", a.ackChannel, "the channel that acknowledges frames (default PERCEPTION_TIMING)")
        ->group(opt)->type_name("NAME");
    app.add_option("--ack-timeout-ms", a.ackTimeoutMs, "(default 1000)")
        ->group(opt)->check(cl::integerIn(1, 600000))->type_name("MS");
    app.add_flag("--loop", a.loop, "folder, video: start again at the end")->group(opt);
    app.add_option("--count", a.count, "stop after N published frames")
        ->group(opt)->check(cl::integerIn(1, INT64_MAX))->type_name("N");
    app.add_option("--format", format,
                   "folder, video: pixel format of image_t (default yuyv; nv12 cuts an odd last row); device: "
                   "nv12 asks the driver for NV12 instead of YUYV (either is published as the driver delivers it)")
        ->group(opt)->check(cl::oneOf({"yuyv", "mjpeg", "nv12"}));
    app.add_option("--jpeg-quality", a.jpegQuality, "mjpeg: quality of re-encoded frames (default 95; JPEG files pass as they are)")
        ->group(opt)->check(cl::integerIn(1, 100))->type_name("Q");
    app.add_flag("--sidecar-utime", a.sidecarUtime, "folder: utime from the sidecar (default: the time the frame is published)")
        ->group(opt);
    firstFrameIdOption = app.add_option("--first-frame-id", firstFrameId,
                   "frame_id of the first frame per camera (default: 30 Hz periods since the epoch, so a restarted "
                   "camera process continues above its old ids)")
        ->group(opt)->check(cl::integerIn(0, INT64_MAX / 2))->type_name("N");
    app.add_option("--url", a.url, "(default udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608)")
        ->group(opt)->type_name("LCM_URL");
    app.add_flag("--json", a.json, "print a JSON summary line on stdout at the end")->group(opt);
    app.add_flag("--quiet", a.quiet, "no progress lines on stderr")->group(opt);
    app.add_option("--robot", a.robot,
                   "this robot's overlays of the camera files and the calibration, config/robots/NAME/ "
                   "(default $EEBALL_ROBOT; docs/configuration.md)")
        ->group(opt)->type_name("NAME");
    app.add_option("--location", a.location,
                   "this location's overlays (camera settings for its lighting), config/locations/NAME/ "
                   "(default $EEBALL_LOCATION)")
        ->group(opt)->type_name("NAME");

    const std::string pose = "the pose in image_t";
    app.add_flag("--pose-from-sidecar", a.poseFromSidecar,
                 "folder: the frame's rotation and translation, or the pose of its robot_state (NAO V6 "
                 "kinematics); a frame without either is skipped")
        ->group(pose);
    app.add_flag("--pose-from-robot-state", a.poseFromState,
                 "subscribe ROBOT_STATE and fill in each camera's pose at the capture time (two states "
                 "interpolated); a frame without a usable state (missing, stale, invalid) is dropped and counted")
        ->group(pose);
    app.add_option("--state-channel", a.stateChannel, "(default ROBOT_STATE)")->group(pose)->type_name("NAME");
    app.add_option("--state-max-age-ms", a.stateMaxAgeMs, "(default 30) states further apart or older than this are stale")
        ->group(pose)->check(cl::integerIn(1, 10000))->type_name("MS");
    app.add_option("--state-wait-ms", a.stateWaitMs,
                   "(default 1000) before the first frame, wait up to this long for the first state (a state "
                   "publisher started with the camera, a subscription that is still joining); 0: do not wait")
        ->group(pose)->check(cl::integerIn(0, 60000))->type_name("MS");
    app.add_option("--robot-calibration", a.robotCalibration,
                   "camera offsets (default <data root>/config/robot/calibration.toml)")
        ->group(pose)->type_name("FILE");
  }
};
} // namespace

CameraOptions parseCameraOptions(int argc, const char* const* argv)
{
  CameraOptions a;
  const eeball::framework::ConfigOverlays fromEnvironment = eeball::framework::configOverlays();
  a.robot = fromEnvironment.robot;
  a.location = fromEnvironment.location;
  Line line(a);
  try
  {
    line.cmd.app().parse(argc, argv);
  }
  catch(const CLI::CallForHelp&)
  {
    a.help = true;
    return a;
  }
  catch(const CLI::ParseError& e)
  {
    throw UsageError(cl::describe(e, line.cmd.app()));
  }
  auto usageError = [](const std::string& msg) { throw UsageError(msg); };
  if(!line.camera.empty())
    a.camera = line.camera == "bottom" ? 1 : 0;
  a.mjpeg = line.format == "mjpeg";
  a.nv12 = line.format == "nv12";
  if(line.firstFrameIdOption->count())
    a.firstFrameId = line.firstFrameId;
  if(!line.size.empty())
  {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    if(std::sscanf(line.size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w < 2 ||
       h < 1 || w > 8192 || h > 8192 || w % 2)
      usageError("--size must be WIDTHxHEIGHT with an even width (640x480, 1280x960), got '" + line.size + "'");
    a.width = w;
    a.height = h;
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

std::string cameraUsage()
{
  CameraOptions a;
  return Line(a).cmd.help();
}
} // namespace eeball::camera
