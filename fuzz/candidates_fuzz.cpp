// libFuzzer target: the candidate stage (field colour, scan lines, field
// boundary, candidates, patches) on arbitrary images and camera poses. The
// input's first bytes choose the image size, the intrinsics and the pose
// (any doubles: NaN, infinities, non-rotations, cameras below the ground or
// looking at the sky) and the image layout (bit 1 of the pose's valid byte: NV12, its height
// rounded up to even, else YUYV); the rest are the pixels (repeated to fill).
// Must never crash; candidates must stay within the cap and finite.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "eeball/framework/ModuleManager.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"

namespace
{
eeball::framework::ModuleManager& manager()
{
  static std::unique_ptr<eeball::framework::ModuleManager> mm = [] {
    const toml::table config = eeball::framework::parseConfigText(
        "[providers]\nFieldColor = \"FieldColorProvider\"\nScanLines = \"ScanLinesProvider\"\n"
        "FieldBoundary = \"FieldBoundaryProvider\"\nBallCandidates = \"BallCandidateProvider\"\n"
        "BallPatches = \"BallPatchProvider\"\n",
        "candidates_fuzz.toml");
    return std::make_unique<eeball::framework::ModuleManager>("candidates_fuzz.toml", config,
                                                      std::set<std::string>{"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
  }();
  return *mm;
}

template<typename T> T take(const uint8_t*& p, size_t& n)
{
  T v{};
  if(n >= sizeof(T))
  {
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    n -= sizeof(T);
  }
  return v;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  eeball::framework::ModuleManager& mm = manager();
  eeball::framework::Blackboard& bb = mm.blackboard();
  const uint8_t* p = data;
  size_t n = size;
  const int width = 2 * (1 + take<uint8_t>(p, n) % 160);   // 2..320, even
  const int height = 1 + take<uint8_t>(p, n) % 240;
  CameraInfo& info = bb.get<CameraInfo>("CameraInfo");
  info.width = width;
  info.height = height;
  info.fx = take<double>(p, n);
  info.fy = take<double>(p, n);
  info.cx = take<double>(p, n);
  info.cy = take<double>(p, n);
  info.valid = true;
  CameraMatrix& matrix = bb.get<CameraMatrix>("CameraMatrix");
  Eigen::Matrix3d r;
  for(int i = 0; i < 9; ++i)
    r(i / 3, i % 3) = take<double>(p, n);
  Eigen::Vector3d t;
  for(int i = 0; i < 3; ++i)
    t(i) = take<double>(p, n);
  matrix.cameraToRobot.linear() = r;
  matrix.cameraToRobot.translation() = t;
  const uint8_t flags = take<uint8_t>(p, n);
  matrix.valid = flags & 1;
  const bool nv12 = flags & 2;
  BallPrediction& prediction = bb.get<BallPrediction>("BallPrediction");
  prediction.valid = take<uint8_t>(p, n) & 1;
  prediction.x = take<float>(p, n);
  prediction.y = take<float>(p, n);
  prediction.radius = take<float>(p, n);
  Image& image = bb.get<Image>("Image");
  image.valid = true;
  if(nv12)
  {
    // one buffer as a camera delivers it: the Y plane, then the U V plane (the same stride)
    const int h = (height + 1) & ~1;
    info.height = h;
    static cv::Mat buffer;
    buffer.create(h * 3 / 2, width, CV_8UC1);
    for(size_t i = 0; i < buffer.total(); ++i)
      buffer.data[i] = n ? p[i % n] : static_cast<uint8_t>(i * 37);
    image.setNv12(buffer.rowRange(0, h), cv::Mat(h / 2, width / 2, CV_8UC2, buffer.ptr(h), buffer.step[0]));
  }
  else
  {
    cv::Mat yuyv(height, width, CV_8UC2);
    const size_t bytes = static_cast<size_t>(width) * height * 2;
    for(size_t i = 0; i < bytes; ++i)
      yuyv.data[i] = n ? p[i % n] : static_cast<uint8_t>(i * 37);
    image.setYuyv(yuyv);
  }
  mm.runFrame();
  const BallCandidates& candidates = bb.get<BallCandidates>("BallCandidates");
  const BallPatches& patches = bb.get<BallPatches>("BallPatches");
  if(candidates.candidates.size() > 80 || patches.patches.size() != candidates.candidates.size())
    __builtin_trap();
  for(const BallCandidate& c : candidates.candidates)
    if(!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.radius) || c.radius <= 0)
      __builtin_trap();
  return 0;
}
