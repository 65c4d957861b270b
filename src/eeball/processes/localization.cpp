// The localization process: ball percepts of both cameras in (BALL_PERCEPT), the robot's
// odometry in (ROBOT_STATE, optional), the filtered ball model out (BALL_MODEL) after every
// percept and, while no percepts come, on a timer so that the model's timeout fires.
//
// Robot states only update the odometry history; before each run of the graph the odometry at
// the update's time is interpolated from it into RobotOdometry (invalid without recent states:
// then the model does not compensate the robot's motion, as with old logs). Robot states that
// do not decode, or hold NaN/∞ or implausible odometry, are counted and ignored.
//
//   build/bin/localization [--config config/localization.modules.toml] [--url URL] [--print-graph]
#include <algorithm>
#include <cstdio>

#include "eeball/framework/Stopwatch.h"
#include "eeball/infrastructure/MessageConversion.h"
#include "eeball/infrastructure/RawSubscription.h"
#include "eeball/processes/FilterProcess.h"
#include "eeball/processes/RobotOdometryInput.h"
#include "eeball/representations/BallModel.h"
#include "eeball/representations/BallPerceptInput.h"
#include "eeball/representations/RobotOdometry.h"

namespace
{
using eeball::processes::RobotStateResult;

class Localization : public eeball::processes::FilterProcess
{
  BallPerceptInput* input_ = nullptr;
  RobotOdometry* odometry_ = nullptr;
  const BallModel* model_ = nullptr;
  int64_t lastPerceptUtime_ = 0;  ///< the percept clock (image capture time)
  int64_t lastPerceptWall_ = 0;   ///< wall clock when it arrived

  std::string robotStateChannel_ = "ROBOT_STATE";
  int odometryMaxAgeMs_ = 100;
  std::unique_ptr<eeball::processes::OdometryHistory> history_;
  int64_t robotStates_ = 0, rejected_[4] = {0, 0, 0, 0}, dropped_ = 0, restarts_ = 0;

  void configure(eeball::processes::ProcessSection& process) override
  {
    robotStateChannel_ = process.get<std::string>("robot_state_channel", robotStateChannel_);
    odometryMaxAgeMs_ = process.get<int>("odometry_max_age_ms", odometryMaxAgeMs_, true, 0, 10000);
    history_ = std::make_unique<eeball::processes::OdometryHistory>(int64_t(odometryMaxAgeMs_) * 1000);
  }
  bool subscribeMore(eeball::infrastructure::RawSubscriptions& subscriptions) override
  {
    if(robotStateChannel_.empty())
      return true;  // "": no odometry
    if(!subscriptions.subscribe(robotStateChannel_, [this](const uint8_t* data, std::size_t size, const char*) {
         onRobotState(data, size);
       }))
    {
      std::fprintf(stderr, "localization: cannot subscribe to %s\n", robotStateChannel_.c_str());
      return false;
    }
    std::fprintf(stderr, "localization: odometry from %s\n", robotStateChannel_.c_str());
    return true;
  }
  void onRobotState(const uint8_t* data, std::size_t size)
  {
    eeball::processes::OdometrySample sample;
    const RobotStateResult r = eeball::processes::decodeRobotOdometry(data, size, sample);
    if(r != RobotStateResult::ok)
    {
      const int64_t n = ++rejected_[static_cast<int>(r)];
      if(n % 100 == 1)
        std::fprintf(stderr, "localization: %lld robot states rejected on %s (%s)\n", static_cast<long long>(n),
                     robotStateChannel_.c_str(), eeball::processes::name(r));
      return;
    }
    ++robotStates_;
    switch(history_->push(sample))
    {
      case eeball::processes::OdometryHistory::PushResult::dropped: ++dropped_; break;
      case eeball::processes::OdometryHistory::PushResult::restarted:
        ++restarts_;
        std::fprintf(stderr, "localization: odometry restarted on %s (seq or time went back)\n",
                     robotStateChannel_.c_str());
        break;
      default: break;
    }
  }
  void setOdometry()
  {
    // the pose the model will be in after this update (a percept older than the model is fused into it)
    *odometry_ = history_->at(std::max(input_->now, model_->utime));
  }

  void bind(eeball::framework::ModuleManager& modules) override
  {
    input_ = &modules.blackboard().get<BallPerceptInput>("BallPerceptInput");
    odometry_ = &modules.blackboard().get<RobotOdometry>("RobotOdometry");
    model_ = &modules.blackboard().get<BallModel>("BallModel");
    lastPerceptUtime_ = lastPerceptWall_ = eeball::framework::wallMicros();
    if(!history_)
      history_ = std::make_unique<eeball::processes::OdometryHistory>(int64_t(odometryMaxAgeMs_) * 1000);
  }
  bool onMessage(const uint8_t* data, std::size_t size, int64_t wallNow) override
  {
    spl::ball_percept_t m;
    if(!eeball::infrastructure::decodeFixed(data, size, m))
      return false;
    input_->percept = eeball::infrastructure::fromMessage(m);
    input_->hasPercept = true;
    input_->now = input_->percept.utime;
    lastPerceptUtime_ = std::max(lastPerceptUtime_, input_->percept.utime);
    lastPerceptWall_ = wallNow;
    setOdometry();
    return true;
  }
  void onIdle(int64_t wallNow) override
  {
    // time on the percept clock, advanced by wall time since the last percept (works for replayed logs too)
    input_->now = lastPerceptUtime_ + (wallNow - lastPerceptWall_);
    input_->hasPercept = false;
    setOdometry();
  }
  void publish(lcm::LCM& lcm, const std::string& channel) override
  {
    const spl::ball_model_t msg = eeball::infrastructure::toMessage(*model_);
    lcm.publish(channel, &msg);
  }
  void onStop() override
  {
    if(robotStateChannel_.empty())
      return;
    std::fprintf(stderr,
                 "localization: %lld robot states used, rejected: %lld undecodable, %lld non_finite, %lld implausible; "
                 "%lld out of order, %lld odometry restarts\n",
                 static_cast<long long>(robotStates_), static_cast<long long>(rejected_[1]),
                 static_cast<long long>(rejected_[2]), static_cast<long long>(rejected_[3]),
                 static_cast<long long>(dropped_), static_cast<long long>(restarts_));
  }
};
} // namespace

int main(int argc, char** argv)
{
  Localization process;
  return process.run(argc, argv,
                     {"localization", "config/localization.modules.toml", "percept_channel", "BALL_PERCEPT",
                      "model_channel", "BALL_MODEL", "tick_ms", 100, "BallPerceptInput", "BallModel",
                      {"RobotOdometry"}});
}
