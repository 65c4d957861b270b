#include "eeball/kinematics/RobotStateBuffer.h"

#include <cmath>
#include <numbers>

namespace eeball::kinematics
{
namespace
{
double lerp(double a, double b, double w) { return a + (b - a) * w; }

/// on the shorter arc, for the odometry rotation (it is not wrapped, but may be)
double lerpAngle(double a, double b, double w)
{
  const double d = std::remainder(b - a, 2 * std::numbers::pi);
  return a + d * w;
}
} // namespace

const char* RobotStateBuffer::name(Result r)
{
  switch(r)
  {
    case Result::ok: return "ok";
    case Result::missing: return "state_missing";
    case Result::stale: return "state_stale";
    case Result::invalid: return "state_invalid";
  }
  return "?";
}

bool RobotStateBuffer::push(const RobotState& state)
{
  if(!states_.empty() && state.utime <= states_.back().utime)
    return false;
  states_.push_back(state);
  while(states_.size() > capacity_)
    states_.pop_front();
  return true;
}

void RobotStateBuffer::interpolate(const RobotState& before, const RobotState& after, double w, RobotState& out)
{
  out = w < 0.5 ? before : after;  // discrete fields (support foot) from the nearer state
  for(int j = 0; j < numJoints; ++j)
    out.joints[j] = lerp(before.joints[j], after.joints[j], w);
  out.torsoRoll = lerp(before.torsoRoll, after.torsoRoll, w);
  out.torsoPitch = lerp(before.torsoPitch, after.torsoPitch, w);
  out.odometry.x() = lerp(before.odometry.x(), after.odometry.x(), w);
  out.odometry.y() = lerp(before.odometry.y(), after.odometry.y(), w);
  out.odometry.z() = lerpAngle(before.odometry.z(), after.odometry.z(), w);
}
} // namespace eeball::kinematics
