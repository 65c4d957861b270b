// camera_matrix: the camera poses the kinematics give for one robot state, to check the chain by hand.
//
//   camera_matrix --state STATE.json [--json] [--calibration FILE | --robot NAME]
//
// STATE.json: {"joints": {"HeadYaw": 0.0, "HeadPitch": 0.3, "LHipPitch": -0.4, ...},
//              "imu": {"roll": 0.0, "pitch": 0.0}, "support": "both"}
// radians; joints left out are 0; support left, right or both (default both).
// Prints each camera's camera-to-ground pose (robot ground frame, camera frame as in
// messages/image_t.lcm): translation in metres and the row-major rotation.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "eeball/commandline/CommandLine.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/DataPaths.h"
#include "eeball/kinematics/CameraCalibrationFile.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "eeball/kinematics/RobotStateJson.h"

namespace k = eeball::kinematics;
using nlohmann::json;

namespace
{
k::RobotState readState(const std::string& path)
{
  std::ifstream in(path);
  if(!in)
    throw std::runtime_error("cannot read " + path);
  const json j = json::parse(in, nullptr, false, true);
  if(j.is_discarded())
    throw std::runtime_error(path + ": not JSON");
  return k::robotStateFromJson(j, path);
}

json pose(const Eigen::Isometry3d& p)
{
  json rotation = json::array();
  for(int r = 0; r < 3; ++r)
    rotation.push_back({p.linear()(r, 0), p.linear()(r, 1), p.linear()(r, 2)});
  return {{"translation", {p.translation().x(), p.translation().y(), p.translation().z()}}, {"rotation", rotation}};
}

void printText(const char* name, const Eigen::Isometry3d& p)
{
  const Eigen::Vector3d t = p.translation() * 1000.0;
  const Eigen::Vector3d axis = p.linear().col(0);  // the optical axis in ground coordinates
  const double deg = 180.0 / M_PI;
  std::printf("%s camera: position (%.2f, %.2f, %.2f) mm, looks %.2f deg down, %.2f deg left\n", name, t.x(), t.y(),
              t.z(), -std::asin(axis.z()) * deg, std::atan2(axis.y(), axis.x()) * deg);
  for(int r = 0; r < 3; ++r)
    std::printf("  [% .6f % .6f % .6f]\n", p.linear()(r, 0), p.linear()(r, 1), p.linear()(r, 2));
}
} // namespace

int main(int argc, char** argv)
{
  std::string state, calibration, robot;
  bool asJson = false;
  eeball::commandline::CommandLine cl(
      "camera_matrix",
      "The camera poses the kinematics give for one robot state.\n"
      "STATE.json: {\"joints\": {\"HeadYaw\": 0.0, \"HeadPitch\": 0.3, ...}, \"imu\": {\"roll\": 0.0, \"pitch\": 0.0},\n"
      "             \"support\": \"both\"}   radians; joints left out are 0; support left|right|both",
      "--state STATE.json [--json] [--calibration FILE | --robot NAME]");
  CLI::App& app = cl.app();
  app.footer("Exit codes: 0 ok, 2 usage or an unreadable/invalid state or calibration file.");
  app.add_option("--state", state, "the robot state (JSON)")->required()->type_name("STATE.json");
  app.add_flag("--json", asJson,
               "{\"top\": {\"translation\": [x, y, z], \"rotation\": [[...], [...], [...]]}, \"bottom\": ...} "
               "(camera-to-ground, metres, row-major rotation)");
  auto* cal = app.add_option("--calibration", calibration,
                             "per-robot corrections (default: none; e.g. config/robot/calibration.toml)")
                  ->type_name("FILE");
  app.add_option("--robot", robot,
                 "this robot's corrections: config/robot/calibration.toml under the data root with the robot's "
                 "overlay config/robots/NAME/robot/calibration.toml (docs/configuration.md)")
      ->type_name("NAME")
      ->excludes(cal);
  if(const auto exit = cl.parse(argc, argv))
    return *exit;
  try
  {
    if(!robot.empty())
    {
      eeball::framework::setConfigOverlays({robot, ""});
      calibration = eeball::framework::dataPath("config/robot/calibration.toml");
    }
    const k::RobotState s = readState(state);
    const k::CameraCalibration c = calibration.empty() ? k::CameraCalibration{} : k::loadCameraCalibration(calibration);
    const Eigen::Isometry3d top = k::cameraToGround(s, k::Camera::top, {}, c);
    const Eigen::Isometry3d bottom = k::cameraToGround(s, k::Camera::bottom, {}, c);
    if(asJson)
      std::cout << json{{"top", pose(top)}, {"bottom", pose(bottom)}}.dump() << "\n";
    else
    {
      std::printf("torso %.2f mm above the ground\n", k::torsoToGround(s, {}, c).translation().z() * 1000.0);
      printText("top", top);
      printText("bottom", bottom);
    }
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "camera_matrix: %s\n", e.what());
    return 2;
  }
  return 0;
}
