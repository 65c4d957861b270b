#pragma once
// Reads a robot's camera calibration (config/robot/calibration.toml): degrees in the file.
//   [top]    roll = 0.0  pitch = 0.0  yaw = 0.0
//   [bottom] roll = 0.0  pitch = 0.0  yaw = 0.0
//   [body]   roll = 0.0  pitch = 0.0
#include <string>

#include "eeball/kinematics/NaoKinematics.h"

namespace eeball::kinematics
{
/// Throws framework::ConfigError naming the file and line for a bad file (unknown keys, values
/// that are not numbers, corrections beyond +-20 degrees).
CameraCalibration loadCameraCalibration(const std::string& path);
} // namespace eeball::kinematics
