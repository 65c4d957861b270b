#include "eeball/camera/CameraConfigSet.h"

#include "eeball/framework/DataPaths.h"

namespace eeball::camera
{
std::string defaultCameraFile(int camera)
{
  return eeball::framework::dataPath(camera == 1 ? "config/camera/bottom.toml" : "config/camera/top.toml");
}

std::string CameraConfigSet::fileOf(int camera) const
{
  return !file_.empty() && (!camera_ || *camera_ == camera) ? file_ : defaultCameraFile(camera);
}

const CameraConfig& CameraConfigSet::get(int camera)
{
  auto it = loaded_.find(camera);
  if(it != loaded_.end())
    return it->second;
  return loaded_.emplace(camera, loadCameraConfig(fileOf(camera))).first->second;
}
} // namespace eeball::camera
