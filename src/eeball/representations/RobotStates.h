#pragma once
// The recent robot states (ROBOT_STATE, messages/robot_state_t.lcm), oldest first: written by the
// perception process before each frame (not a module), like IncomingImage. CameraMatrixProvider
// looks up the state at the image's capture time in them (kinematics::RobotStateBuffer).
#include <cstdint>
#include <vector>

#include "eeball/kinematics/NaoKinematics.h"

struct RobotStates
{
  std::vector<eeball::kinematics::RobotState> states;  ///< strictly increasing utime, oldest first
  int64_t version = 0;     ///< +1 whenever states changed (a module can skip an unchanged copy)
  int64_t received = 0;    ///< ROBOT_STATE messages that arrived
  int64_t rejected = 0;    ///< of these: undecodable, or out of time order
};
