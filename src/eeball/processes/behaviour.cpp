// The behaviour process: ball models in (BALL_MODEL), a decision out
// (BEHAVIOUR_STATUS) for each. Without models (localization down) it keeps
// deciding on a timer with "ball unknown", so the robot searches.
//
//   build/bin/behaviour [--config config/behaviour.modules.toml] [--url URL] [--print-graph]
#include "eeball/framework/Stopwatch.h"
#include "eeball/infrastructure/MessageConversion.h"
#include "eeball/processes/FilterProcess.h"
#include "eeball/representations/BehaviourInput.h"
#include "eeball/representations/BehaviourStatus.h"

namespace
{
class Behaviour : public eeball::processes::FilterProcess
{
  BehaviourInput* input_ = nullptr;
  const BehaviourStatus* status_ = nullptr;
  int64_t lastModelUtime_ = 0;  ///< the model clock
  int64_t lastModelWall_ = 0;

  void bind(eeball::framework::ModuleManager& modules) override
  {
    input_ = &modules.blackboard().get<BehaviourInput>("BehaviourInput");
    status_ = &modules.blackboard().get<BehaviourStatus>("BehaviourStatus");
    lastModelUtime_ = lastModelWall_ = eeball::framework::wallMicros();
  }
  bool onMessage(const uint8_t* data, std::size_t size, int64_t wallNow) override
  {
    spl::ball_model_t m;
    if(!eeball::infrastructure::decodeFixed(data, size, m))
      return false;
    input_->ballModel = eeball::infrastructure::fromMessage(m);
    input_->now = lastModelUtime_ = input_->ballModel.utime;
    lastModelWall_ = wallNow;
    return true;
  }
  void onIdle(int64_t wallNow) override
  {
    input_->ballModel = BallModel{};  // no model for a while: decide on "ball unknown"
    input_->ballModel.lost = true;
    input_->now = lastModelUtime_ + (wallNow - lastModelWall_);
  }
  void publish(lcm::LCM& lcm, const std::string& channel) override
  {
    const spl::behaviour_status_t msg = eeball::infrastructure::toMessage(*status_);
    lcm.publish(channel, &msg);
  }
};
} // namespace

int main(int argc, char** argv)
{
  Behaviour process;
  return process.run(argc, argv,
                     {"behaviour", "config/behaviour.modules.toml", "model_channel", "BALL_MODEL", "status_channel",
                      "BEHAVIOUR_STATUS", "stale_ms", 500, "BehaviourInput", "BehaviourStatus"});
}
