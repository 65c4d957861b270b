#pragma once
// Frames from a V4L2 capture device (the NAO V6's two cameras; NV12 cameras such as the Booster
// K1's): format negotiation (YUYV or NV12 at the requested size), frame rate, controls by name, mmap buffers queued and dequeued with poll(),
// driver timestamps on the wall clock of image_t.utime. V4l2Capture is one open device;
// V4l2Source keeps one running: a device that stalls or disappears is reported, counted and
// reopened with backoff. All system calls go through V4l2Device, so the tests run this code
// against a fake device.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "eeball/camera/V4l2Device.h"

namespace eeball::camera
{
struct V4l2Settings
{
  std::string path = "/dev/video0";
  int width = 640;                 ///< requested size; the NAO V6 cameras deliver 640x480 and 1280x960
  int height = 480;
  int fps = 30;
  int buffers = 4;                 ///< mmap buffers requested (the driver may grant more or fewer, at least 2)
  int timeoutMs = 1000;            ///< no frame within this time: a stall (the device is reopened)
  bool acceptOtherSize = false;    ///< take the size the driver offers instead of failing
  bool preferNv12 = false;         ///< ask for NV12 instead of YUYV (either is taken where the driver offers it)
  /// controls by normalized name ("exposure_auto", "gain", "white_balance_temperature", ...), applied in
  /// this order (CameraConfig puts the *auto* controls first)
  std::vector<std::pair<std::string, int64_t>> controls;
  int64_t backoffMinUs = 100000;   ///< first wait before a reopen; doubles per failed attempt ...
  int64_t backoffMaxUs = 2000000;  ///< ... up to this
};

class V4l2Error : public std::runtime_error
{
public:
  enum class Kind
  {
    deviceMissing,      ///< no such device / cannot open it
    notCapture,         ///< not a streaming video capture device
    formatUnsupported,  ///< neither YUYV nor NV12, or not at the requested size (without acceptOtherSize)
    control,            ///< unknown control, value out of range, control refused
    io,                 ///< buffers, streaming, or a device gone while opening
  };
  V4l2Error(Kind kind, const std::string& what) : std::runtime_error(what), kind(kind) {}
  Kind kind;
};

struct V4l2Frame
{
  std::vector<uint8_t> data;  ///< YUYV (stride * height bytes) or NV12 (stride * height * 3 / 2 bytes)
  int width = 0, height = 0, stride = 0;
  bool nv12 = false;          ///< the device delivers NV12 (image_t FORMAT_NV12), else YUYV
  int64_t utime = 0;          ///< capture time, µs since the epoch
  bool driverTimestamp = false;  ///< utime from the driver's CLOCK_MONOTONIC stamp (else: dequeue time)
  uint32_t sequence = 0;      ///< the driver's frame counter
};

struct V4l2ControlInfo
{
  uint32_t id = 0;
  std::string name;           ///< normalized: lower case, runs of other characters become one '_'
  std::string label;          ///< as the driver names it
  int64_t minimum = 0, maximum = 0, step = 1, defaultValue = 0;
  uint32_t type = 0, flags = 0;
};

/// "White Balance Temperature, Auto" -> "white_balance_temperature_auto" (v4l2-ctl's names).
std::string normalizeControlName(const std::string& label);

/// Driver timestamp (CLOCK_MONOTONIC, µs) -> µs since the epoch, with the offset between the two
/// clocks read now.
int64_t monotonicToWall(int64_t monotonicUs, int64_t monotonicNowUs, int64_t wallNowUs);

class V4l2Capture
{
public:
  V4l2Capture(V4l2Device& device, V4l2Settings settings);
  ~V4l2Capture();
  V4l2Capture(const V4l2Capture&) = delete;
  V4l2Capture& operator=(const V4l2Capture&) = delete;

  /// Opens, negotiates, sets the controls, maps and queues the buffers, starts streaming; throws
  /// V4l2Error (and leaves the device closed).
  void open();
  void close();
  bool isOpen() const { return fd_ >= 0; }

  enum class Grab
  {
    frame,        ///< out holds a frame
    stall,        ///< no frame within settings.timeoutMs
    lost,         ///< the device reported an error (ENODEV, EIO, ...): it must be reopened
    corrupt,      ///< the driver flagged the buffer (V4L2_BUF_FLAG_ERROR) or it is short; requeued
    interrupted,  ///< a signal ended the wait
  };
  /// Waits for the next frame, copies it into out and queues the buffer again.
  Grab grab(V4l2Frame& out);

  int width() const { return width_; }
  int height() const { return height_; }
  int stride() const { return stride_; }
  bool nv12() const { return nv12_; }  ///< the negotiated format is NV12 (else YUYV)
  double fps() const { return fps_; }           ///< what the driver set (0: it does not say)
  std::size_t bufferCount() const { return buffers_.size(); }
  const std::string& driver() const { return driver_; }
  const std::string& card() const { return card_; }
  const std::vector<V4l2ControlInfo>& availableControls() const { return controls_; }
  const std::string& lastError() const { return lastError_; }   ///< why the last grab was not a frame
  const std::vector<std::string>& warnings() const { return warnings_; }  ///< from the last open()

private:
  void negotiateFormat();
  void setFrameRate();
  void enumerateControls();
  void applyControls();
  void mapBuffers();
  int xioctl(unsigned long request, void* arg);
  [[noreturn]] void fail(V4l2Error::Kind kind, const std::string& what);

  V4l2Device& dev_;
  V4l2Settings s_;
  int fd_ = -1;
  bool streaming_ = false;
  int width_ = 0, height_ = 0, stride_ = 0;
  bool nv12_ = false;
  std::size_t frameBytes_ = 0;  ///< one frame: stride * height (YUYV), stride * height * 3 / 2 (NV12)
  uint32_t sizeImage_ = 0;
  double fps_ = 0;
  std::string driver_, card_, lastError_;
  std::vector<std::string> warnings_;
  std::vector<V4l2ControlInfo> controls_;
  struct Buffer
  {
    void* start = nullptr;
    std::size_t length = 0;
  };
  std::vector<Buffer> buffers_;
};

/// A device kept running: stalls and losses are reported (report), counted and end in a reopen
/// after a backoff; only the first open's errors are the caller's (they throw V4l2Error).
class V4l2Source
{
public:
  struct Counters
  {
    int64_t frames = 0;
    int64_t stalls = 0;          ///< no frame within the timeout
    int64_t losses = 0;          ///< device errors while streaming (ENODEV, EIO, ...)
    int64_t corrupt = 0;         ///< buffers the driver flagged or short ones
    int64_t reopens = 0;         ///< successful reopens
    int64_t reopenFailures = 0;  ///< attempts that failed (device still gone)
  };
  using Report = std::function<void(const std::string&)>;

  V4l2Source(V4l2Device& device, V4l2Settings settings, Report report);
  /// The first open: throws V4l2Error (device missing, format it cannot deliver, bad control).
  void start();
  /// The next frame; false only when stop() says so (checked between attempts and during backoff).
  bool next(V4l2Frame& out, const std::function<bool()>& stop);
  const Counters& counters() const { return counters_; }
  const V4l2Capture& capture() const { return capture_; }

private:
  void waitBackoff(const std::function<bool()>& stop);
  V4l2Device& dev_;
  V4l2Settings s_;
  V4l2Capture capture_;
  Report report_;
  Counters counters_;
  int64_t backoffUs_;
};
} // namespace eeball::camera
