#pragma once
// ROBOT_STATE off the wire: robot_state_t decoded without trusting its bytes, converted to
// kinematics::RobotState and kept (the newest `capacity`, in time order) for the processing
// thread. The LCM receive thread calls push(); the processing thread copies a snapshot into the
// blackboard's RobotStates before each frame. Nothing here throws on bad input.
//
// decode() + toRobotState() + check() are the one reading of ROBOT_STATE (perception, localization's
// odometry, eeball.native), with one rule for what a state is worth:
//   undecodable  wrong size or fingerprint, LCM decoding failed, unknown support_foot: dropped, counted
//   implausible  utime <= 0, odometry beyond 10 km or 1e6 rad: dropped, counted
//   nonFinite    a NaN or infinity in the joints, IMU or odometry: the state is invalid, its values are
//                used by no one. Perception keeps it, so that a frame whose capture time needs it is
//                rejected (state_invalid, CameraMatrixProvider) instead of being interpolated across it;
//                localization drops it (its odometry is not used).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>

#include "eeball/kinematics/NaoKinematics.h"
#include "eeball/representations/RobotStates.h"
#include "spl/robot_state_t.hpp"

namespace eeball::infrastructure
{
class RobotStateReceiver
{
public:
  enum class Result
  {
    ok,
    decodeFailed,  ///< wrong size or fingerprint, LCM decoding failed, unknown support_foot
    implausible,   ///< check(): utime <= 0 or odometry beyond 10 km / 1e6 rad
    outOfOrder,    ///< utime not after the newest state (a state older by > restartUs restarts instead)
  };

  /// check() of a decoded state (see above).
  enum class Check
  {
    ok,
    implausible,
    nonFinite,
  };

  /// @param capacity   states kept (256 at 100 Hz: 2.5 s)
  /// @param restartUs  a state this much older than the newest is a publisher restart: the kept
  ///                   states are dropped and it is kept (instead of being out of order)
  explicit RobotStateReceiver(std::size_t capacity = 256, int64_t restartUs = 1000000)
    : capacity_(capacity < 2 ? 2 : capacity), restartUs_(restartUs) {}

  /// Decodes one message (any bytes) and keeps the state; thread-safe.
  Result push(const uint8_t* data, std::size_t size, std::string* detail = nullptr);
  /// Keeps a decoded state; thread-safe.
  Result push(const kinematics::RobotState& state);

  /// Copies the kept states and counters into out unless out.version is already the current one.
  void snapshot(RobotStates& out) const;

  int64_t received() const;
  int64_t rejected() const;

  /// Decodes one robot_state_t from raw bytes (fixed size: exactly the encoded size).
  static bool decode(const uint8_t* data, std::size_t size, spl::robot_state_t& msg, std::string& detail);
  /// The message in the kinematics library's types (joints, IMU, support, odometry as they are).
  static kinematics::RobotState toRobotState(const spl::robot_state_t& msg);
  /// The rule for a decoded state (see above); detail says what is wrong.
  static Check check(const kinematics::RobotState& state, std::string* detail = nullptr);
  static const char* checkName(Check c);  ///< "ok", "implausible", "non_finite"

private:
  Result keep(const kinematics::RobotState& state);  // mutex held

  const std::size_t capacity_;
  const int64_t restartUs_;
  mutable std::mutex mutex_;
  std::deque<kinematics::RobotState> states_;
  int64_t version_ = 0;
  int64_t received_ = 0;
  int64_t rejected_ = 0;
};
} // namespace eeball::infrastructure
