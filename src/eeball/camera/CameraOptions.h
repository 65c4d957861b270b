#pragma once
// The camera process's command line: one source (device, folder, video) and its options, checked
// as a whole before anything is opened (docs/camera.md lists every option).
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace eeball::camera
{
/// Exit codes of the camera process (docs/camera.md).
namespace exit_code
{
constexpr int ok = 0;
constexpr int failure = 1;     ///< LCM cannot be used
constexpr int usage = 2;       ///< bad command line or config file
constexpr int device = 3;      ///< device missing, not a capture device, cannot deliver the format or a control
constexpr int unreadable = 4;  ///< unreadable folder, frames.jsonl or video file; no frame at all
} // namespace exit_code

/// A bad command line; what() says what is wrong (the process exits with exit_code::usage).
class UsageError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct CameraOptions
{
  bool help = false;  ///< --help: print cameraUsage() and do nothing else
  std::string device, folder, video;
  std::optional<int> camera;  ///< 0 top, 1 bottom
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
  bool nv12 = false;  ///< --format nv12: folder and video frames as NV12; a device is asked for NV12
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
  std::string robot, location;  ///< the config overlays (docs/configuration.md); default $EEBALL_ROBOT, $EEBALL_LOCATION
};

/// The options of argv[1..argc); throws UsageError for an unknown option, a missing or out-of-range
/// value, no source or two, and options that do not go together.
CameraOptions parseCameraOptions(int argc, const char* const* argv);

/// The --help text.
std::string cameraUsage();
} // namespace eeball::camera
