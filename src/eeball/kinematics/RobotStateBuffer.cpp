#include "eeball/kinematics/RobotStateBuffer.h"

#include <cmath>
#include <numbers>

namespace eeball::kinematics
{
namespace
{
double lerp(double a, double b, double w) { return a + (b - a) * w; }
/// later - earlier for later >= earlier, without signed overflow for any int64 pair (hostile utimes)
uint64_t since(int64_t earlier, int64_t later) { return static_cast<uint64_t>(later) - static_cast<uint64_t>(earlier); }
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

RobotStateBuffer::Result RobotStateBuffer::at(int64_t utime, RobotState& out) const
{
  if(states_.empty() || utime < states_.front().utime)
    return Result::missing;
  // first state after utime
  std::size_t hi = 0;
  while(hi < states_.size() && states_[hi].utime <= utime)
    ++hi;
  const RobotState& before = states_[hi - 1];
  if(hi == states_.size() || before.utime == utime)
  {
    // at or after the newest state: hold it for up to maxAge, never extrapolate
    if(since(before.utime, utime) > static_cast<uint64_t>(maxAgeUs_))
      return Result::stale;
    if(!before.finite())
      return Result::invalid;
    out = before;
    out.utime = utime;
    return Result::ok;
  }
  const RobotState& after = states_[hi];
  if(since(before.utime, after.utime) > static_cast<uint64_t>(maxAgeUs_))
    return Result::stale;
  if(!before.finite() || !after.finite())
    return Result::invalid;
  const double w = double(since(before.utime, utime)) / double(since(before.utime, after.utime));
  out = w < 0.5 ? before : after;  // discrete fields (support foot) from the nearer state
  out.utime = utime;
  for(int j = 0; j < numJoints; ++j)
    out.joints[j] = lerp(before.joints[j], after.joints[j], w);
  out.torsoRoll = lerp(before.torsoRoll, after.torsoRoll, w);
  out.torsoPitch = lerp(before.torsoPitch, after.torsoPitch, w);
  out.odometry.x() = lerp(before.odometry.x(), after.odometry.x(), w);
  out.odometry.y() = lerp(before.odometry.y(), after.odometry.y(), w);
  out.odometry.z() = lerpAngle(before.odometry.z(), after.odometry.z(), w);
  return Result::ok;
}
} // namespace eeball::kinematics
