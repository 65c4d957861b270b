// libFuzzer target: arbitrary bytes as an image_t message on a camera channel,
// through ImageReceiver's decoding and validation (the bytes anyone on the
// multicast group can send). Must never crash, hang or allocate without bound.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "eeball/framework/ModuleManager.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ImageStatus.h"
#include "eeball/representations/IncomingImage.h"

namespace
{
eeball::framework::ModuleManager& manager()
{
  static std::unique_ptr<eeball::framework::ModuleManager> mm = [] {
    const std::string path = "/tmp/eeball_fuzz_receiver.toml";
    std::ofstream(path) << "[providers]\nImageStatus = \"ImageReceiver\"\nImage = \"ImageReceiver\"\n"
                           "CameraInfo = \"ImageReceiver\"\nCameraMatrix = \"ImageReceiver\"\n"
                           "[parameters.ImageReceiver]\nmaxWidth = 1280\nmaxHeight = 960\nreorderWindow = 0\n";
    return std::make_unique<eeball::framework::ModuleManager>(path, std::set<std::string>{"IncomingImage"});
  }();
  return *mm;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  eeball::framework::ModuleManager& mm = manager();
  IncomingImage& in = mm.blackboard().get<IncomingImage>("IncomingImage");
  in = IncomingImage{data, size, (size & 1) ? CameraId::bottom : CameraId::top, 0};
  mm.runFrame();
  const ImageStatus& status = mm.blackboard().get<ImageStatus>("ImageStatus");
  const Image& image = mm.blackboard().get<Image>("Image");
  if(status.accepted && (!image.valid || image.width() <= 0 || image.height() <= 0))
    __builtin_trap();  // an accepted frame must be a usable image
  return 0;
}
