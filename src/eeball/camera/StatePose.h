#pragma once
// --pose-from-robot-state: ROBOT_STATE in, the camera's pose at a capture time out (two states
// interpolated; a missing, stale or invalid state counted by reason in CameraStats::stateRejects).
#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <lcm/lcm-cpp.hpp>

#include "eeball/camera/CameraStats.h"
#include "eeball/infrastructure/RawSubscription.h"
#include "eeball/kinematics/CameraCalibrationFile.h"
#include "eeball/kinematics/RobotStateBuffer.h"

namespace eeball::camera
{
class StatePose
{
public:
  /// Subscribes to channel; throws std::runtime_error when LCM refuses.
  StatePose(lcm::LCM& lcm, const std::string& channel, int maxAgeMs, CameraStats& stats);

  void setCalibration(const eeball::kinematics::CameraCalibration& c) { calibration_ = c; }

  /// Before the first frame: a camera started together with its state publisher would otherwise drop
  /// its first frames as state_missing while the first states are still on their way.
  /// false: none came within the time (the frames are then dropped and counted as usual).
  bool waitForFirstState(int ms);

  /// The camera-to-ground pose of `camera` (0 top, 1 bottom) at utime; false: no usable state
  /// (counted by reason).
  bool pose(int64_t utime, int camera, Eigen::Isometry3d& out);

private:
  void onState(const uint8_t* data, std::size_t size);

  lcm::LCM& lcm_;
  CameraStats& stats_;
  eeball::kinematics::RobotStateBuffer buffer_;
  int64_t maxAgeUs_;
  int64_t newest_ = INT64_MIN;
  eeball::kinematics::CameraCalibration calibration_;
  eeball::infrastructure::RawSubscriptions subs_;
};
} // namespace eeball::camera
