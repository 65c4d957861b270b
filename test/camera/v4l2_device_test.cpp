// The V4L2 capture on a real device, where the machine has one (/dev/video*, or the device named
// by $EEBALL_TEST_VIDEO_DEVICE): YUYV 640x480 (or the size it offers), five frames with driver
// timestamps near the wall clock. Without a usable device it prints why and exits 77 (ctest SKIP).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../common/Check.h"
#include "eeball/camera/V4l2Capture.h"

int main()
{
  using namespace eeball::camera;
  std::vector<std::string> devices;
  if(const char* env = std::getenv("EEBALL_TEST_VIDEO_DEVICE"); env && *env)
    devices.push_back(env);
  else
  {
    std::error_code ec;
    for(const auto& e : std::filesystem::directory_iterator("/dev", ec))
      if(e.path().filename().string().rfind("video", 0) == 0)
        devices.push_back(e.path().string());
    std::sort(devices.begin(), devices.end());
  }
  if(devices.empty())
  {
    std::printf("SKIPPED: this machine has no /dev/video* device (set EEBALL_TEST_VIDEO_DEVICE to name one)\n");
    return 77;
  }
  SystemV4l2Device sys;
  std::string reasons;
  for(const std::string& path : devices)
  {
    V4l2Settings s;
    s.path = path;
    s.acceptOtherSize = true;
    s.timeoutMs = 2000;
    V4l2Capture c(sys, s);
    try
    {
      c.open();
    }
    catch(const V4l2Error& e)
    {
      reasons += std::string("\n  ") + e.what();
      continue;
    }
    std::printf("%s: '%s' (%s) YUYV %dx%d stride %d, %.1f fps, %zu buffers\n", path.c_str(), c.card().c_str(),
                c.driver().c_str(), c.width(), c.height(), c.stride(), c.fps(), c.bufferCount());
    V4l2Frame f;
    int64_t last = 0;
    int frames = 0;
    for(int attempt = 0; attempt < 20 && frames < 5; ++attempt)
    {
      const V4l2Capture::Grab g = c.grab(f);
      if(g == V4l2Capture::Grab::corrupt)
        continue;
      CHECK(g == V4l2Capture::Grab::frame);
      if(g != V4l2Capture::Grab::frame)
      {
        std::fprintf(stderr, "%s: %s\n", path.c_str(), c.lastError().c_str());
        break;
      }
      CHECK(f.width == c.width() && f.height == c.height() && f.data.size() == std::size_t(f.stride) * f.height);
      CHECK(f.utime > last);
      CHECK(std::llabs(f.utime - eeball::camera::SystemV4l2Device().wallMicros()) < 5000000);
      last = f.utime;
      ++frames;
    }
    CHECK(frames == 5);
    return testing_support::finish("v4l2_device");
  }
  std::printf("SKIPPED: no device here delivers YUYV:%s\n", reasons.c_str());
  return 77;
}
