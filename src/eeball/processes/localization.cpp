// The localization process: ball percepts of both cameras in (BALL_PERCEPT),
// the filtered ball model out (BALL_MODEL) after every percept and, while no
// percepts come, on a timer so that the model's timeout fires.
//
//   build/bin/localization [--config config/localization.modules.toml] [--url URL] [--print-graph]
#include "eeball/framework/Stopwatch.h"
#include "eeball/infrastructure/MessageConversion.h"
#include "eeball/processes/FilterProcess.h"
#include "eeball/representations/BallModel.h"
#include "eeball/representations/BallPerceptInput.h"

namespace
{
class Localization : public eeball::processes::FilterProcess
{
  BallPerceptInput* input_ = nullptr;
  const BallModel* model_ = nullptr;
  int64_t lastPerceptUtime_ = 0;  ///< the percept clock (image capture time)
  int64_t lastPerceptWall_ = 0;   ///< wall clock when it arrived

  void bind(eeball::framework::ModuleManager& modules) override
  {
    input_ = &modules.blackboard().get<BallPerceptInput>("BallPerceptInput");
    model_ = &modules.blackboard().get<BallModel>("BallModel");
    lastPerceptUtime_ = lastPerceptWall_ = eeball::framework::wallMicros();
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
    return true;
  }
  void onIdle(int64_t wallNow) override
  {
    // time on the percept clock, advanced by wall time since the last percept (works for replayed logs too)
    input_->now = lastPerceptUtime_ + (wallNow - lastPerceptWall_);
    input_->hasPercept = false;
  }
  void publish(lcm::LCM& lcm, const std::string& channel) override
  {
    const spl::ball_model_t msg = eeball::infrastructure::toMessage(*model_);
    lcm.publish(channel, &msg);
  }
};
} // namespace

int main(int argc, char** argv)
{
  Localization process;
  return process.run(argc, argv,
                     {"localization", "config/localization.modules.toml", "percept_channel", "BALL_PERCEPT",
                      "model_channel", "BALL_MODEL", "tick_ms", 100, "BallPerceptInput", "BallModel"});
}
