#include "eeball/infrastructure/RobotStateReceiver.h"

#include <algorithm>
#include <cmath>

namespace eeball::infrastructure
{
bool RobotStateReceiver::decode(const uint8_t* data, std::size_t size, spl::robot_state_t& msg, std::string& detail)
{
  // robot_state_t has no variable-length field: a valid message is exactly this long
  static const std::size_t expected = [] {
    spl::robot_state_t empty{};
    return static_cast<std::size_t>(empty.getEncodedSize());
  }();
  if(!data || size != expected)
  {
    detail = "message of " + std::to_string(size) + " bytes, a robot_state_t has " + std::to_string(expected);
    return false;
  }
  int64_t hash = 0;
  for(int i = 0; i < 8; ++i)
    hash = static_cast<int64_t>((static_cast<uint64_t>(hash) << 8) | data[i]);
  if(hash != spl::robot_state_t::getHash())
  {
    detail = "fingerprint does not match spl.robot_state_t (another message type on the robot state channel?)";
    return false;
  }
  if(msg.decode(data, 0, static_cast<int>(size)) < 0)
  {
    detail = "LCM decoding failed";
    return false;
  }
  if(msg.support_foot != spl::robot_state_t::SUPPORT_LEFT && msg.support_foot != spl::robot_state_t::SUPPORT_RIGHT &&
     msg.support_foot != spl::robot_state_t::SUPPORT_BOTH)
  {
    detail = "unknown support_foot " + std::to_string(msg.support_foot);
    return false;
  }
  return true;
}

kinematics::RobotState RobotStateReceiver::toRobotState(const spl::robot_state_t& msg)
{
  kinematics::RobotState s;
  s.utime = msg.utime;
  for(int j = 0; j < kinematics::numJoints; ++j)
    s.joints[static_cast<std::size_t>(j)] = msg.joints[j];
  s.torsoRoll = msg.torso_roll;
  s.torsoPitch = msg.torso_pitch;
  s.support = static_cast<kinematics::Support>(msg.support_foot);
  s.odometry = Eigen::Vector3d(msg.odometry_x, msg.odometry_y, msg.odometry_rotation);
  return s;
}

RobotStateReceiver::Check RobotStateReceiver::check(const kinematics::RobotState& s, std::string* detail)
{
  if(!s.finite())
  {
    if(detail)
      *detail = "NaN or infinity in the joints, IMU or odometry";
    return Check::nonFinite;
  }
  constexpr double kMaxDistance = 1e4, kMaxRotation = 1e6;  // a counter beyond these is broken
  if(s.utime <= 0 || std::fabs(s.odometry.x()) > kMaxDistance || std::fabs(s.odometry.y()) > kMaxDistance ||
     std::fabs(s.odometry.z()) > kMaxRotation)
  {
    if(detail)
      *detail = s.utime <= 0 ? "utime " + std::to_string(s.utime) + " <= 0" : std::string("odometry beyond 10 km or 1e6 rad");
    return Check::implausible;
  }
  return Check::ok;
}

const char* RobotStateReceiver::checkName(Check c)
{
  switch(c)
  {
    case Check::ok: return "ok";
    case Check::implausible: return "implausible";
    case Check::nonFinite: return "non_finite";
  }
  return "?";
}

RobotStateReceiver::Result RobotStateReceiver::push(const uint8_t* data, std::size_t size, std::string* detail)
{
  spl::robot_state_t msg;
  std::string why;
  if(!decode(data, size, msg, why))
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++received_;
    ++rejected_;
    if(detail)
      *detail = why;
    return Result::decodeFailed;
  }
  const kinematics::RobotState state = toRobotState(msg);
  if(check(state, &why) == Check::implausible)  // a non-finite state is kept: see the header
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++received_;
    ++rejected_;
    if(detail)
      *detail = why;
    return Result::implausible;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ++received_;
  const Result r = keep(state);
  if(r != Result::ok)
  {
    ++rejected_;
    if(detail)
      *detail = "utime " + std::to_string(state.utime) + " not after the newest state " +
                std::to_string(states_.back().utime);
  }
  return r;
}

RobotStateReceiver::Result RobotStateReceiver::push(const kinematics::RobotState& state)
{
  std::lock_guard<std::mutex> lock(mutex_);
  ++received_;
  const Result r = keep(state);
  if(r != Result::ok)
    ++rejected_;
  return r;
}

RobotStateReceiver::Result RobotStateReceiver::keep(const kinematics::RobotState& state)
{
  ++version_;  // the counters change in any case
  if(!states_.empty() && state.utime <= states_.back().utime)
  {
    // unsigned difference: utime is whatever the sender wrote
    if(static_cast<uint64_t>(states_.back().utime) - static_cast<uint64_t>(state.utime) <= static_cast<uint64_t>(restartUs_))
      return Result::outOfOrder;
    states_.clear();  // the publisher restarted (or its clock jumped back): its old states are void
  }
  if(states_.size() >= capacity_)
    states_.pop_front();
  states_.push_back(state);
  return Result::ok;
}

void RobotStateReceiver::snapshot(RobotStates& out) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  out.received = received_;
  out.rejected = rejected_;
  if(out.version == version_)
    return;
  out.states.assign(states_.begin(), states_.end());  // reuses out's capacity
  out.version = version_;
}

int64_t RobotStateReceiver::received() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

int64_t RobotStateReceiver::rejected() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return rejected_;
}
} // namespace eeball::infrastructure
