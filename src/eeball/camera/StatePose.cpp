#include "eeball/camera/StatePose.h"

#include <algorithm>
#include <stdexcept>

#include "eeball/camera/LcmWait.h"
#include "eeball/framework/Stopwatch.h"
#include "eeball/infrastructure/RobotStateReceiver.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "spl/robot_state_t.hpp"

namespace eeball::camera
{
namespace k = eeball::kinematics;
using eeball::framework::wallMicros;

StatePose::StatePose(lcm::LCM& lcm, const std::string& channel, int maxAgeMs, CameraStats& stats)
  : lcm_(lcm), stats_(stats), buffer_(int64_t(maxAgeMs) * 1000, 512), maxAgeUs_(int64_t(maxAgeMs) * 1000), subs_(lcm)
{
  if(!subs_.subscribe(channel, [this](const uint8_t* data, std::size_t size, const char*) { onState(data, size); }))
    throw std::runtime_error("cannot subscribe to " + channel);
}

bool StatePose::waitForFirstState(int ms)
{
  handleUntil(lcm_, wallMicros() + int64_t(ms) * 1000, [&] { return buffer_.size() != 0; });
  return buffer_.size() != 0;
}

bool StatePose::pose(int64_t utime, int camera, Eigen::Isometry3d& out)
{
  drain(lcm_);
  // a frame is dequeued shortly after its capture: give the state after its capture time up to
  // the age limit to arrive, so that the pose is interpolated rather than held
  if(newest_ < utime)
    handleUntil(lcm_, wallMicros() + std::min<int64_t>(maxAgeUs_, 20000), [&] { return newest_ >= utime; });
  k::RobotState s;
  const auto r = buffer_.at(utime, s);
  if(r != k::RobotStateBuffer::Result::ok)
  {
    ++stats_.stateRejects[k::RobotStateBuffer::name(r)];
    return false;
  }
  out = k::cameraToGround(s, camera == 0 ? k::Camera::top : k::Camera::bottom, k::NaoDimensions{}, calibration_);
  if(!out.matrix().allFinite())
  {
    ++stats_.stateRejects["state_invalid"];
    return false;
  }
  return true;
}

void StatePose::onState(const uint8_t* data, std::size_t size)
{
  ++stats_.robotStates;
  spl::robot_state_t msg;
  std::string detail;
  if(!eeball::infrastructure::RobotStateReceiver::decode(data, size, msg, detail))
  {
    ++stats_.robotStatesRejected;
    return;
  }
  k::RobotState s = eeball::infrastructure::RobotStateReceiver::toRobotState(msg);
  // the processes' one rule: implausible states are dropped; non-finite ones kept (the frames that need
  // them get no pose)
  if(eeball::infrastructure::RobotStateReceiver::check(s) == eeball::infrastructure::RobotStateReceiver::Check::implausible)
  {
    ++stats_.robotStatesRejected;
    return;
  }
  if(buffer_.size() != 0 && s.utime + 1000000 < newest_)
    buffer_.clear();  // a publisher restart (its clock went back by more than a second)
  if(!buffer_.push(s))
    ++stats_.robotStatesRejected;
  else
    newest_ = s.utime;
}
} // namespace eeball::camera
