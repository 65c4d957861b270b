// The camera process's V4L2 handling against a fake device (FakeV4l2Device.h): format
// negotiation, frame rate, controls, the buffer queue, timestamps, stalls and device loss.
//   v4l2_capture_test <case>
#include <functional>
#include <map>
#include <string>

#include "../common/Check.h"
#include "FakeV4l2Device.h"
#include "eeball/camera/V4l2Capture.h"

namespace
{
using namespace eeball::camera;
using eeball::camera::test::FakeV4l2Device;

V4l2Settings settings(int w = 640, int h = 480)
{
  V4l2Settings s;
  s.path = "/dev/fake0";
  s.width = w;
  s.height = h;
  return s;
}

V4l2Error::Kind openError(V4l2Capture& c, std::string* what = nullptr)
{
  try
  {
    c.open();
  }
  catch(const V4l2Error& e)
  {
    if(what)
      *what = e.what();
    return e.kind;
  }
  throw std::runtime_error("open() did not fail");
}

bool never() { return false; }

void testNegotiation()
{
  FakeV4l2Device dev;
  {
    V4l2Capture c(dev, settings());
    c.open();
    CHECK(c.isOpen());
    CHECK(c.width() == 640 && c.height() == 480 && c.stride() == 1280);
    CHECK(c.fps() == 30 && dev.requestedFps == 30);
    CHECK(c.bufferCount() == 4 && dev.bufferCount() == 4 && dev.queuedCount() == 4);
    CHECK(dev.streamOns == 1);
    CHECK(c.card() == "Fake NAO camera" && c.driver() == "fake");
    CHECK(c.warnings().empty());
  }
  // the destructor stops streaming, unmaps every buffer and closes
  CHECK(dev.streamOffs == 1 && dev.munmaps == 4 && dev.closes == 1);

  // 1280x960 as the NAO V6 offers it
  V4l2Capture big(dev, settings(1280, 960));
  big.open();
  CHECK(big.width() == 1280 && big.height() == 960 && big.stride() == 2560);
  big.close();

  // padded rows: the stride is the driver's bytesperline
  dev.rowPadding = 64;
  V4l2Capture padded(dev, settings());
  padded.open();
  CHECK(padded.stride() == 1344);
  V4l2Frame f;
  CHECK(padded.grab(f) == V4l2Capture::Grab::frame);
  CHECK(f.stride == 1344 && f.data.size() == 1344u * 480u);
  padded.close();
  dev.rowPadding = 0;

  // the frame rate the driver grants is reported with a warning
  dev.maxFps = 15;
  V4l2Capture slow(dev, settings());
  slow.open();
  CHECK(slow.fps() == 15);
  CHECK(slow.warnings().size() == 1 && slow.warnings()[0].find("15") != std::string::npos);
  slow.close();
  dev.maxFps = 30;

  // a driver without frame-rate control still streams
  dev.timePerFrame = false;
  V4l2Capture noRate(dev, settings());
  noRate.open();
  CHECK(noRate.fps() == 0 && !noRate.warnings().empty());
}

void testOtherSize()
{
  FakeV4l2Device dev;
  dev.sizes = {{640, 480}};
  std::string what;
  V4l2Capture strict(dev, settings(1280, 960));
  CHECK(openError(strict, &what) == V4l2Error::Kind::formatUnsupported);
  CHECK(what.find("1280x960") != std::string::npos && what.find("640x480") != std::string::npos);
  CHECK(!strict.isOpen() && dev.closes == 1);  // a failed open leaves nothing open

  V4l2Settings s = settings(1280, 960);
  s.acceptOtherSize = true;
  V4l2Capture lenient(dev, s);
  lenient.open();
  CHECK(lenient.width() == 640 && lenient.height() == 480);
  CHECK(lenient.warnings().size() == 1 && lenient.warnings()[0].find("640x480") != std::string::npos);
}

void testNv12()
{
  // a camera that delivers NV12 (the Booster K1's): taken when asked for, and when it is what the
  // driver offers instead of YUYV (with a warning); stride = bytesperline of the Y plane, frames of
  // stride * height * 3 / 2 bytes
  FakeV4l2Device dev;
  dev.pixelFormat = V4L2_PIX_FMT_NV12;
  dev.sizes = {{544, 448}, {640, 480}};
  V4l2Settings s = settings(544, 448);
  s.preferNv12 = true;
  {
    V4l2Capture c(dev, s);
    c.open();
    CHECK(dev.askedPixelFormat == V4L2_PIX_FMT_NV12);
    CHECK(c.nv12() && c.width() == 544 && c.height() == 448 && c.stride() == 544 && c.warnings().empty());
    V4l2Frame f;
    CHECK(c.grab(f) == V4l2Capture::Grab::frame);
    CHECK(f.nv12 && f.stride == 544 && f.data.size() == 544u * 448u * 3u / 2u);
  }
  dev.rowPadding = 32;
  V4l2Capture offered(dev, settings(640, 480));
  offered.open();
  CHECK(dev.askedPixelFormat == V4L2_PIX_FMT_YUYV);
  CHECK(offered.nv12() && offered.stride() == 672);
  CHECK(offered.warnings().size() == 1 && offered.warnings()[0].find("NV12") != std::string::npos);
  V4l2Frame f;
  CHECK(offered.grab(f) == V4l2Capture::Grab::frame);
  CHECK(f.nv12 && f.data.size() == 672u * 480u * 3u / 2u);
  offered.close();
  // a YUYV camera asked for NV12 gives YUYV (with a warning)
  FakeV4l2Device yuyv;
  V4l2Settings asksNv12 = settings();
  asksNv12.preferNv12 = true;
  V4l2Capture other(yuyv, asksNv12);
  other.open();
  CHECK(!other.nv12() && other.stride() == 1280);
  CHECK(other.warnings().size() == 1 && other.warnings()[0].find("YUYV") != std::string::npos);
  CHECK(other.grab(f) == V4l2Capture::Grab::frame);
  CHECK(!f.nv12 && f.data.size() == 1280u * 480u);
  // NV12 of an odd height has no whole 2 x 2 blocks
  FakeV4l2Device odd;
  odd.pixelFormat = V4L2_PIX_FMT_NV12;
  odd.sizes = {{640, 481}};
  V4l2Settings oddSize = settings(640, 481);
  std::string what;
  V4l2Capture c(odd, oddSize);
  CHECK(openError(c, &what) == V4l2Error::Kind::formatUnsupported && what.find("NV12") != std::string::npos);
}

void testUnsupported()
{
  FakeV4l2Device dev;
  dev.pixelFormat = V4L2_PIX_FMT_MJPEG;
  std::string what;
  V4l2Capture c(dev, settings());
  CHECK(openError(c, &what) == V4l2Error::Kind::formatUnsupported);
  CHECK(what.find("YUYV") != std::string::npos && what.find("MJPG") != std::string::npos);

  FakeV4l2Device out;
  out.captureCapability = false;
  V4l2Capture c2(out, settings());
  CHECK(openError(c2) == V4l2Error::Kind::notCapture);

  FakeV4l2Device noStream;
  noStream.streamingCapability = false;
  V4l2Capture c3(noStream, settings());
  CHECK(openError(c3, &what) == V4l2Error::Kind::notCapture);
  CHECK(what.find("streaming") != std::string::npos);

  FakeV4l2Device missing;
  missing.exists = false;
  V4l2Capture c4(missing, settings());
  CHECK(openError(c4, &what) == V4l2Error::Kind::deviceMissing);
  CHECK(what.find("/dev/fake0") != std::string::npos && what.find("No such file") != std::string::npos);

  // V4l2Source::start() reports the same errors (the process exits with code 3)
  V4l2Source src(missing, settings(), [](const std::string&) {});
  CHECK_THROWS_WITH(src.start(), "cannot open");
}

void testControls()
{
  CHECK(normalizeControlName("White Balance Temperature, Auto") == "white_balance_temperature_auto");
  CHECK(normalizeControlName("Exposure Time, Absolute") == "exposure_time_absolute");
  CHECK(normalizeControlName("  Gain ") == "gain");

  FakeV4l2Device dev;
  V4l2Settings s = settings();
  s.controls = {{"auto_exposure", 1}, {"white_balance_automatic", 0}, {"exposure_time_absolute", 300}, {"gain", 100}};
  V4l2Capture c(dev, s);
  c.open();
  CHECK(dev.controlWrites.size() == 4);
  CHECK(dev.controlWrites[0] == std::make_pair(uint32_t(V4L2_CID_EXPOSURE_AUTO), int32_t(1)));  // in the given order
  CHECK(dev.controlWrites[2] == std::make_pair(uint32_t(V4L2_CID_EXPOSURE_ABSOLUTE), int32_t(300)));
  CHECK(dev.controlWrites[3] == std::make_pair(uint32_t(V4L2_CID_GAIN), int32_t(100)));
  // every control listed, none of the class entries
  CHECK(c.availableControls().size() == dev.controls.size() - 1);
  c.close();

  std::string what;
  s.controls = {{"gamma", 1}};
  V4l2Capture unknown(dev, s);
  CHECK(openError(unknown, &what) == V4l2Error::Kind::control);
  CHECK(what.find("no control 'gamma'") != std::string::npos && what.find("gain") != std::string::npos &&
        what.find("white_balance_temperature") != std::string::npos);

  s.controls = {{"gain", 5000}};
  V4l2Capture range(dev, s);
  CHECK(openError(range, &what) == V4l2Error::Kind::control);
  CHECK(what.find("outside [0, 1023]") != std::string::npos);

  dev.controls[4].flags = V4L2_CTRL_FLAG_READ_ONLY;
  s.controls = {{"gain", 5}};
  V4l2Capture ro(dev, s);
  CHECK(openError(ro, &what) == V4l2Error::Kind::control);
  CHECK(what.find("read-only") != std::string::npos);
}

void testBufferCycle()
{
  FakeV4l2Device dev;
  V4l2Capture c(dev, settings());
  c.open();
  V4l2Frame f;
  for(int n = 0; n < 25; ++n)  // many more frames than buffers: each one is queued again
  {
    CHECK(c.grab(f) == V4l2Capture::Grab::frame);
    CHECK(f.sequence == uint32_t(n));
    CHECK(f.width == 640 && f.height == 480 && f.stride == 1280 && f.data.size() == 1280u * 480u);
    CHECK(f.data[0] == FakeV4l2Device::pattern(n, 0) && f.data[1000] == FakeV4l2Device::pattern(n, 1000) &&
          f.data.back() == FakeV4l2Device::pattern(n, f.data.size() - 1));
    CHECK(dev.queuedCount() == 4);
  }
  CHECK(dev.framesDelivered == 25);

  // the driver flags a buffer as corrupt, or delivers a short one: skipped, the buffer goes back
  dev.corruptFrame = 25;
  dev.shortFrame = 26;
  CHECK(c.grab(f) == V4l2Capture::Grab::corrupt && c.lastError().find("corrupt") != std::string::npos);
  CHECK(dev.queuedCount() == 4);
  CHECK(c.grab(f) == V4l2Capture::Grab::corrupt && c.lastError().find("short frame") != std::string::npos);
  CHECK(c.grab(f) == V4l2Capture::Grab::frame && f.sequence == 27);

  // grabbing a closed device is a loss, not a crash
  c.close();
  CHECK(c.grab(f) == V4l2Capture::Grab::lost);
}

void testTimestamps()
{
  FakeV4l2Device dev;
  V4l2Capture c(dev, settings());
  c.open();
  V4l2Frame f;
  CHECK(c.grab(f) == V4l2Capture::Grab::frame);
  // the driver's CLOCK_MONOTONIC stamp, 5 ms before the dequeue, on the wall clock
  const int64_t stampMono = dev.mono - dev.captureToDequeueUs;
  CHECK(f.driverTimestamp);
  CHECK(f.utime == stampMono + dev.wallMinusMono);
  CHECK(f.utime == dev.wallMicros() - 5000);
  const int64_t first = f.utime;
  CHECK(c.grab(f) == V4l2Capture::Grab::frame);
  CHECK(f.utime - first == dev.frameIntervalUs);  // 30 fps apart
  CHECK(monotonicToWall(1000, 2000, 1767225600000000) == 1767225599999000);

  // a driver without monotonic stamps: the dequeue time on the wall clock
  dev.monotonicTimestamps = false;
  CHECK(c.grab(f) == V4l2Capture::Grab::frame);
  CHECK(!f.driverTimestamp && f.utime == dev.wallMicros());
}

void testStallReopens()
{
  FakeV4l2Device dev;
  dev.stallAfterFrames = 3;
  V4l2Settings s = settings();
  s.timeoutMs = 500;
  std::vector<std::string> reports;
  V4l2Source src(dev, s, [&](const std::string& m) { reports.push_back(m); });
  src.start();
  V4l2Frame f;
  for(int n = 0; n < 3; ++n)
    CHECK(src.next(f, never) && f.sequence == uint32_t(n));
  const int64_t before = dev.mono;
  CHECK(src.next(f, never));  // stalls, is reopened, delivers again
  CHECK(dev.stalled());
  CHECK(f.sequence == 3);
  CHECK(src.counters().stalls == 1 && src.counters().reopens == 1 && src.counters().losses == 0);
  CHECK(dev.opens == 2 && dev.closes == 1 && dev.streamOns == 2);
  // it waited the timeout (500 ms), then the first backoff (100 ms, in 50 ms slices)
  CHECK(dev.sleeps.size() == 2 && dev.sleeps[0] == 50000 && dev.sleeps[1] == 50000);
  CHECK(dev.mono - before >= 600000);
  CHECK(reports.size() == 2 && reports[0].find("stalled") != std::string::npos &&
        reports[0].find("no frame within 500 ms") != std::string::npos &&
        reports[1].find("reopened") != std::string::npos);
  for(int n = 4; n < 10; ++n)
    CHECK(src.next(f, never) && f.sequence == uint32_t(n));
  CHECK(src.counters().frames == 10);
}

void testDeviceLoss()
{
  FakeV4l2Device dev;
  dev.loseAfterFrames = 2;
  dev.openFailuresAfterLoss = 3;  // gone for three attempts, then back (plugged in again)
  std::vector<std::string> reports;
  V4l2Source src(dev, settings(), [&](const std::string& m) { reports.push_back(m); });
  src.start();
  V4l2Frame f;
  CHECK(src.next(f, never) && src.next(f, never));
  CHECK(src.next(f, never));  // ENODEV, three failed reopens, then frames again
  CHECK(src.counters().losses == 1 && src.counters().reopenFailures == 3 && src.counters().reopens == 1);
  CHECK(dev.failedOpens == 3 && dev.opens == 2);
  CHECK(f.sequence == 2);
  // backoff 100, 200, 400, 800 ms before the four attempts (in 50 ms slices)
  int64_t slept = 0;
  for(int64_t us : dev.sleeps)
    slept += us;
  CHECK(slept == 1500000);
  CHECK(!reports.empty() && reports[0].find("device lost") != std::string::npos &&
        reports[0].find("No such device") != std::string::npos);
  CHECK(reports[1].find("reopen failed") != std::string::npos);
  // after a frame the backoff starts again at the minimum
  CHECK(src.next(f, never) && f.sequence == 3);
}

void testStopDuringBackoff()
{
  FakeV4l2Device dev;
  dev.loseAfterFrames = 1;
  dev.openFailuresAfterLoss = 1000000;  // never back
  V4l2Settings s = settings();
  s.backoffMaxUs = 400000;
  V4l2Source src(dev, s, [](const std::string&) {});
  src.start();
  V4l2Frame f;
  CHECK(src.next(f, never));
  int calls = 0;
  auto stopAfter = [&] { return dev.sleeps.size() > 100 || ++calls > 100000; };
  CHECK(!src.next(f, stopAfter));  // keeps trying, never fatal, until asked to stop
  CHECK(src.counters().losses == 1 && src.counters().reopenFailures >= 10);
  for(int64_t us : dev.sleeps)
    CHECK(us <= 50000);
  // the backoff stops growing at its maximum: 400 ms = 8 slices per attempt
  CHECK(src.counters().reopenFailures <= 101 / 8 + 4);
}
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"negotiation", testNegotiation}, {"other_size", testOtherSize}, {"unsupported", testUnsupported},
      {"nv12", testNv12},
      {"controls", testControls},       {"buffer_cycle", testBufferCycle}, {"timestamps", testTimestamps},
      {"stall_reopen", testStallReopens}, {"device_loss_reopen", testDeviceLoss},
      {"stop_during_backoff", testStopDuringBackoff}};
  return testing_support::runCases(argc, argv, cases);
}
