// libFuzzer target: arbitrary bytes as the CDR sample of a ROS 2 topic the bridge reads (the bytes
// anyone on the DDS domain can send), through BridgeInputs: the first byte picks the topic (image,
// /tf, /tf_static or camera info), the rest is the sample. The bridge already holds a camera info
// and a static transform to the frame "cam", so that a decodable image goes all the way into an
// encoded image_t. Must never crash, hang or allocate without bound.
#include <cstdint>
#include <vector>

#include "eeball/ros2/BridgeConfig.h"
#include "eeball/ros2/BridgeInputs.h"
#include "eeball/ros2/RosMessages.h"

namespace
{
using namespace eeball::ros2;

BridgeInputs& inputs()
{
  static const BridgeConfig config = parseBridgeConfig(
    "[camera.top]\nimage_topic = \"/image\"\ncamera_info_topic = \"/camera_info\"\n[limits]\nmax_width = 1280\n"
    "max_height = 960\n",
    "fuzz.toml");
  static BridgeInputs* in = [] {
    auto* b = new BridgeInputs(config, 0);
    CameraInfoMsg info;
    info.width = 64;
    info.height = 48;
    info.k = {50, 0, 32, 0, 50, 24, 0, 0, 1};
    const auto infoBytes = encodeCameraInfo(info);
    b->onCameraInfo(0, infoBytes.data(), infoBytes.size());
    TransformStampedMsg t;
    t.header.frameId = "base_footprint";
    t.childFrameId = "cam";
    t.translation[2] = 0.5;
    t.rotation[0] = 0.5;
    t.rotation[1] = -0.5;
    t.rotation[2] = 0.5;
    t.rotation[3] = -0.5;
    const auto tf = encodeTfMessage({t});
    b->onTf(tf.data(), tf.size(), true);
    return b;
  }();
  return *in;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  if(size < 1)
    return 0;
  static std::vector<uint8_t> out;
  BridgeInputs& b = inputs();
  const uint8_t* cdr = data + 1;
  const std::size_t n = size - 1;
  switch(data[0] % 4)
  {
    case 0: b.onImage(0, cdr, n, out); break;
    case 1: b.onTf(cdr, n, false); break;
    case 2: b.onTf(cdr, n, true); break;
    default: b.onCameraInfo(0, cdr, n); break;
  }
  return 0;
}
