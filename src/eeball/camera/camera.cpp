// The camera process: image_t on CAMERA_TOP / CAMERA_BOTTOM from a V4L2 device (the NAO V6's
// cameras), a folder of PNG/JPEG frames or a video file. docs/camera.md describes every option.
//
//   build/bin/camera --device /dev/video0 [--camera top|bottom] [--config FILE]
//   build/bin/camera --folder DIR [--rate HZ | --as-fast-as-possible] [--loop] [--pose-from-sidecar]
//   build/bin/camera --video FILE [--camera top|bottom] [--rate HZ] [--loop]
//
// The parts live beside this file: CameraOptions (the command line), CameraConfigSet (the camera
// files), StatePose (poses from ROBOT_STATE), FrameAcks, FramePublisher, CameraStats (the summary)
// and CameraRuns (the device and the recorded runs).
#include <csignal>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "eeball/camera/CameraConfigSet.h"
#include "eeball/camera/CameraOptions.h"
#include "eeball/camera/CameraRuns.h"
#include "eeball/camera/CameraStats.h"
#include "eeball/camera/FramePublisher.h"
#include "eeball/camera/LcmWait.h"
#include "eeball/camera/StatePose.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/DataPaths.h"
#include "eeball/kinematics/CameraCalibrationFile.h"

namespace cam = eeball::camera;
namespace k = eeball::kinematics;

namespace
{
void onSignal(int) { cam::stopFlag() = 1; }
} // namespace

int main(int argc, char** argv)
{
  cam::CameraOptions a;
  try
  {
    a = cam::parseCameraOptions(argc, argv);
  }
  catch(const cam::UsageError& e)
  {
    std::fprintf(stderr, "camera: %s\n(camera --help lists the options)\n", e.what());
    return cam::exit_code::usage;
  }
  if(a.help)
  {
    std::printf("%s", cam::cameraUsage().c_str());
    return cam::exit_code::ok;
  }
  cam::CameraConfigSet configs(a.config, a.camera);
  k::CameraCalibration calibration;
  try
  {
    // the robot's and the location's overlays of the camera files and the calibration
    eeball::framework::setConfigOverlays({a.robot, a.location});
    // every file the run needs is read before anything is published
    if(!a.device.empty() || !a.video.empty() || a.camera)
      configs.get(a.camera.value_or(0));
    if(a.poseFromState || a.poseFromSidecar)
    {
      const std::string file = !a.robotCalibration.empty() ? a.robotCalibration
                                                           : eeball::framework::dataPath("config/robot/calibration.toml");
      calibration = k::loadCameraCalibration(file);
    }
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return cam::exit_code::usage;
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  lcm::LCM lcm(a.url);
  if(!lcm.good())
  {
    std::fprintf(stderr, "camera: cannot open LCM at %s\n", a.url.c_str());
    return cam::exit_code::failure;
  }
  cam::CameraStats stats;
  cam::FramePublisher pub(lcm, a.firstFrameId);
  std::optional<cam::StatePose> statePose;
  try
  {
    if(a.poseFromState)
    {
      statePose.emplace(lcm, a.stateChannel, a.stateMaxAgeMs, stats);
      statePose->setCalibration(calibration);
      if(a.stateWaitMs > 0 && !statePose->waitForFirstState(a.stateWaitMs) && !a.quiet)
        std::fprintf(stderr, "camera: no %s within %d ms; frames are dropped until one comes\n", a.stateChannel.c_str(),
                     a.stateWaitMs);
    }
    if(!a.device.empty())
      return cam::runDevice(a, lcm, pub, stats, configs, statePose ? &*statePose : nullptr);
    return cam::runRecorded(a, lcm, pub, stats, configs, statePose ? &*statePose : nullptr, calibration);
  }
  catch(const eeball::framework::ConfigError& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return cam::exit_code::usage;
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "camera: %s\n", e.what());
    return cam::exit_code::failure;
  }
}
