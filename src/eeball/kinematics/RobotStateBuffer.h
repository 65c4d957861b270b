#pragma once
// The recent robot states, so that an image gets the pose of its own capture time: the two
// states around that time are interpolated; nothing is extrapolated or guessed.
#include <cstdint>
#include <deque>

#include "eeball/kinematics/NaoKinematics.h"

namespace eeball::kinematics
{
class RobotStateBuffer
{
public:
  enum class Result
  {
    ok,
    missing,   ///< no state at or before the capture time (none yet, or older than the buffer)
    stale,     ///< the states around the capture time are further apart / older than allowed
    invalid,   ///< a state needed for the capture time holds NaN or infinity
  };
  static const char* name(Result r);  ///< "ok", "state_missing", "state_stale", "state_invalid"

  /// @param maxAgeUs  a capture time after the newest state by up to this uses the newest state;
  ///                  two states further apart than this are not interpolated
  explicit RobotStateBuffer(int64_t maxAgeUs = 30000, std::size_t capacity = 256)
    : maxAgeUs_(maxAgeUs < 0 ? 0 : maxAgeUs), capacity_(capacity) {}
  void setMaxAge(int64_t maxAgeUs) { maxAgeUs_ = maxAgeUs < 0 ? 0 : maxAgeUs; }

  /// Adds a state; states must come in time order (an older or equal utime is dropped, false).
  bool push(const RobotState& state);
  /// The state at utime: joints, IMU and odometry interpolated linearly (angles on the shorter arc).
  Result at(int64_t utime, RobotState& out) const { return at(states_, utime, maxAgeUs_, out); }
  /// The same lookup on any random-access range of states in strictly increasing time (a copy
  /// of the buffer's states that another thread filled), with its own age limit.
  template<class States> static Result at(const States& states, int64_t utime, int64_t maxAgeUs, RobotState& out);
  std::size_t size() const { return states_.size(); }
  void clear() { states_.clear(); }

private:
  /// interpolates between two ordered states (both finite), w in [0, 1]
  static void interpolate(const RobotState& before, const RobotState& after, double w, RobotState& out);
  static uint64_t since(int64_t earlier, int64_t later)  // later >= earlier, no signed overflow
  {
    return static_cast<uint64_t>(later) - static_cast<uint64_t>(earlier);
  }

  int64_t maxAgeUs_;
  std::size_t capacity_;
  std::deque<RobotState> states_;
};
template<class States>
RobotStateBuffer::Result RobotStateBuffer::at(const States& states, int64_t utime, int64_t maxAgeUs, RobotState& out)
{
  const uint64_t maxAge = static_cast<uint64_t>(maxAgeUs < 0 ? 0 : maxAgeUs);
  if(states.empty() || utime < states.front().utime)
    return Result::missing;
  std::size_t hi = 0;  // first state after utime
  while(hi < states.size() && states[hi].utime <= utime)
    ++hi;
  const RobotState& before = states[hi - 1];
  if(hi == states.size() || before.utime == utime)
  {
    // at or after the newest state: hold it for up to maxAge, never extrapolate
    if(since(before.utime, utime) > maxAge)
      return Result::stale;
    if(!before.finite())
      return Result::invalid;
    out = before;
    out.utime = utime;
    return Result::ok;
  }
  const RobotState& after = states[hi];
  if(since(before.utime, after.utime) > maxAge)
    return Result::stale;
  if(!before.finite() || !after.finite())
    return Result::invalid;
  interpolate(before, after, double(since(before.utime, utime)) / double(since(before.utime, after.utime)), out);
  out.utime = utime;
  return Result::ok;
}
} // namespace eeball::kinematics
