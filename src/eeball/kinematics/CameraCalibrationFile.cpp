#include "eeball/kinematics/CameraCalibrationFile.h"

#include <numbers>

#include "eeball/framework/Config.h"

namespace eeball::kinematics
{
CameraCalibration loadCameraCalibration(const std::string& path)
{
  const toml::table file = framework::parseConfigFile(path);
  CameraCalibration c;
  constexpr double deg = std::numbers::pi / 180.0;
  auto section = [&](const char* name, std::initializer_list<std::pair<const char*, double*>> fields) {
    const toml::node* node = file.get(name);
    if(!node)
      return;
    const toml::table* t = node->as_table();
    if(!t)
      throw framework::ConfigError(framework::where(path, *node) + ": [" + name + "] must be a table");
    for(const auto& [key, value] : *t)
    {
      bool known = false;
      for(const auto& [field, target] : fields)
        if(key.str() == field)
        {
          *target = framework::configValue<double>(path, value, std::string(name) + "." + field, true, -20, 20) * deg;
          known = true;
        }
      if(!known)
        throw framework::ConfigError(framework::where(path, value) + ": unknown key " + std::string(name) + "." +
                                     std::string(key.str()));
    }
  };
  for(const auto& [key, value] : file)
    if(key.str() != "top" && key.str() != "bottom" && key.str() != "body")
      throw framework::ConfigError(framework::where(path, value) + ": unknown section " + std::string(key.str()) +
                                   " (expected top, bottom, body)");
  section("top", {{"roll", &c.cameraRoll[0]}, {"pitch", &c.cameraPitch[0]}, {"yaw", &c.cameraYaw[0]}});
  section("bottom", {{"roll", &c.cameraRoll[1]}, {"pitch", &c.cameraPitch[1]}, {"yaw", &c.cameraYaw[1]}});
  section("body", {{"roll", &c.bodyRoll}, {"pitch", &c.bodyPitch}});
  return c;
}
} // namespace eeball::kinematics
