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
  Result at(int64_t utime, RobotState& out) const;
  std::size_t size() const { return states_.size(); }
  void clear() { states_.clear(); }

private:
  int64_t maxAgeUs_;
  std::size_t capacity_;
  std::deque<RobotState> states_;
};
} // namespace eeball::kinematics
