#pragma once
// A robot state written by hand or in a sidecar file (camera_matrix --state, the camera
// process's frame sidecars):
//   {"utime": 0, "joints": {"HeadYaw": 0.0, "HeadPitch": 0.3, ...}, "imu": {"roll": 0.0, "pitch": 0.0},
//    "support": "both"}
// radians; every key optional, joints left out are 0, support both by default.
#include <string>

#include <nlohmann/json.hpp>

#include "eeball/kinematics/NaoKinematics.h"

namespace eeball::kinematics
{
/// Throws std::runtime_error naming `where` and the key for unknown keys or joints, values that
/// are not finite numbers, and a support other than left, right or both.
RobotState robotStateFromJson(const nlohmann::json& j, const std::string& where);
} // namespace eeball::kinematics
