#pragma once
// The localization process's side of ROBOT_STATE: the processes' one decoder and rule
// (infrastructure/RobotStateReceiver.h: a message that does not decode, or a state with a NaN or
// infinity anywhere or an implausible time or odometry, is rejected with a reason and counted, never
// used), a short history of the odometry, and the odometry at an update's time (interpolated between
// the two states around it, never extrapolated further than maxAgeUs).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <numbers>
#include <string>

#include "eeball/infrastructure/RobotStateReceiver.h"
#include "eeball/representations/RobotOdometry.h"
#include "spl/robot_state_t.hpp"

namespace eeball::processes
{
struct OdometrySample
{
  int64_t utime = 0;
  int64_t seq = 0;
  double x = 0, y = 0, rotation = 0;
};

enum class RobotStateResult
{
  ok,
  undecodable,   ///< not a robot_state_t of exactly this size
  nonFinite,     ///< NaN or infinity in the joints, IMU or odometry
  implausible,   ///< utime <= 0, or odometry beyond 10 km
};

inline const char* name(RobotStateResult r)
{
  switch(r)
  {
    case RobotStateResult::ok: return "ok";
    case RobotStateResult::undecodable: return "undecodable";
    case RobotStateResult::nonFinite: return "non_finite";
    case RobotStateResult::implausible: return "implausible";
  }
  return "?";
}

/// Decodes the odometry of one ROBOT_STATE message by the processes' one reading of it
/// (RobotStateReceiver::decode and check); out is written only for ok.
inline RobotStateResult decodeRobotOdometry(const void* data, std::size_t size, OdometrySample& out)
{
  spl::robot_state_t message{};
  std::string detail;
  if(!data || !infrastructure::RobotStateReceiver::decode(static_cast<const uint8_t*>(data), size, message, detail))
    return RobotStateResult::undecodable;
  const kinematics::RobotState s = infrastructure::RobotStateReceiver::toRobotState(message);
  switch(infrastructure::RobotStateReceiver::check(s))
  {
    case infrastructure::RobotStateReceiver::Check::nonFinite: return RobotStateResult::nonFinite;
    case infrastructure::RobotStateReceiver::Check::implausible: return RobotStateResult::implausible;
    case infrastructure::RobotStateReceiver::Check::ok: break;
  }
  out = OdometrySample{s.utime, message.seq, s.odometry.x(), s.odometry.y(), s.odometry.z()};
  return RobotStateResult::ok;
}

/// a - b on the circle, in (-pi, pi]
inline double angleDifference(double a, double b)
{
  double d = std::remainder(a - b, 2.0 * std::numbers::pi);
  if(d <= -std::numbers::pi)
    d += 2.0 * std::numbers::pi;
  return d;
}

class OdometryHistory
{
public:
  enum class PushResult
  {
    added,
    restarted,   ///< seq or time went back by more than restartUs: a new segment starts with it
    dropped,     ///< not newer than the newest state (duplicate or slightly out of order)
  };

  /// @param maxAgeUs   an update time up to this after the newest state (or before the oldest)
  ///                   uses that state; further away the odometry is invalid
  /// @param restartUs  a state this much older than the newest one starts a new segment
  explicit OdometryHistory(int64_t maxAgeUs = 100000, int64_t restartUs = 1000000, std::size_t capacity = 512)
    : maxAgeUs_(maxAgeUs), restartUs_(restartUs), capacity_(capacity) {}

  PushResult push(const OdometrySample& s)
  {
    PushResult result = PushResult::added;
    if(!states_.empty())
    {
      const OdometrySample& newest = states_.back();
      if(s.seq < newest.seq || s.utime < newest.utime - restartUs_)
      {
        states_.clear();
        ++segment_;
        result = PushResult::restarted;
      }
      else if(s.utime <= newest.utime)
        return PushResult::dropped;
    }
    states_.push_back(s);
    while(states_.size() > capacity_)
      states_.pop_front();
    return result;
  }

  /// The odometry at utime (invalid where no state is near enough).
  RobotOdometry at(int64_t utime) const
  {
    RobotOdometry o;
    o.utime = utime;
    o.segment = segment_;
    if(states_.empty())
      return o;
    const OdometrySample* use = nullptr;
    if(utime >= states_.back().utime)
      use = utime - states_.back().utime <= maxAgeUs_ ? &states_.back() : nullptr;
    else if(utime <= states_.front().utime)
      use = states_.front().utime - utime <= maxAgeUs_ ? &states_.front() : nullptr;
    else
    {
      std::size_t hi = states_.size() - 1;  // usually near the newest: search from the back
      while(states_[hi - 1].utime >= utime)
        --hi;
      const OdometrySample& a = states_[hi - 1];
      const OdometrySample& b = states_[hi];
      const double f = static_cast<double>(utime - a.utime) / static_cast<double>(b.utime - a.utime);
      o.valid = true;
      o.translation = Eigen::Vector2d(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y));
      o.rotation = a.rotation + f * angleDifference(b.rotation, a.rotation);
      return o;
    }
    if(use)
    {
      o.valid = true;
      o.translation = Eigen::Vector2d(use->x, use->y);
      o.rotation = use->rotation;
    }
    return o;
  }

  std::size_t size() const { return states_.size(); }
  int64_t segment() const { return segment_; }

private:
  int64_t maxAgeUs_, restartUs_;
  std::size_t capacity_;
  std::deque<OdometrySample> states_;
  int64_t segment_ = 0;
};
} // namespace eeball::processes
