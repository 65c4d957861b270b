// The behaviour process: ball models in (BALL_MODEL), a decision out
// (BEHAVIOUR_STATUS) for each. Without models (localization down) it keeps
// deciding on a timer with an invalid model, so the robot searches.
//
//   build/bin/behaviour [--config config/behaviour.modules.toml] [--url URL] [--print-graph]
#include <cerrno>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>

#include "framework/Stopwatch.h"
#include "infrastructure/MessageConversion.h"
#include "infrastructure/RawSubscription.h"
#include "processes/ProcessConfig.h"
#include "processes/ProcessMain.h"
#include "representations/BehaviourInput.h"
#include "representations/BehaviourStatus.h"

namespace
{
struct Behaviour
{
  std::unique_ptr<framework::ModuleManager> modules;
  BehaviourInput* input = nullptr;
  const BehaviourStatus* status = nullptr;
  lcm::LCM* lcm = nullptr;
  std::string statusChannel;
  int64_t lastModelUtime = 0;
  int64_t lastModelWall = 0;
  int64_t rejected = 0;

  void run(int64_t now, const BallModel& model)
  {
    input->now = now;
    input->ballModel = model;
    modules->runFrame();
    const spl::behaviour_status_t msg = infrastructure::toMessage(*status);
    lcm->publish(statusChannel, &msg);
  }

  void onModel(const uint8_t* data, std::size_t size)
  {
    spl::ball_model_t m;
    if(!infrastructure::decodeFixed(data, size, m))
    {
      if(++rejected % 100 == 1)
        std::fprintf(stderr, "behaviour: %lld undecodable messages on the model channel\n", static_cast<long long>(rejected));
      return;
    }
    const BallModel model = infrastructure::fromMessage(m);
    lastModelUtime = model.utime;
    lastModelWall = framework::wallMicros();
    run(model.utime, model);
  }
};
} // namespace

int main(int argc, char** argv)
{
  const processes::Options options = processes::parseOptions(argc, argv, "behaviour", "config/behaviour.modules.toml");
  Behaviour b;
  std::string url, modelChannel;
  int staleMs = 500;
  try
  {
    const toml::table config = framework::parseConfigFile(options.config);
    processes::ProcessSection process(options.config, config);
    url = process.get<std::string>("lcm_url", "udpm://239.255.76.67:7667?ttl=0");
    modelChannel = process.get<std::string>("model_channel", "BALL_MODEL");
    b.statusChannel = process.get<std::string>("status_channel", "BEHAVIOUR_STATUS");
    staleMs = process.get<int>("stale_ms", 500, true, 10, 60000);
    process.rejectUnknownKeys();
    b.modules = std::make_unique<framework::ModuleManager>(options.config, config, std::set<std::string>{"BehaviourInput"});
    if(!b.modules->hasProvider("BehaviourStatus"))
      throw framework::ConfigError(options.config + ": [providers] must choose a provider for BehaviourStatus");
    b.input = &b.modules->blackboard().get<BehaviourInput>("BehaviourInput");
    b.status = &b.modules->blackboard().get<BehaviourStatus>("BehaviourStatus");
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "behaviour: %s\n", e.what());
    return 2;
  }
  if(!options.url.empty())
    url = options.url;
  if(options.printGraph)
  {
    std::printf("%s", b.modules->describe().c_str());
    return 0;
  }
  processes::installStopHandlers();
  lcm::LCM lcm(url);
  if(!lcm.good())
  {
    std::fprintf(stderr, "behaviour: cannot open LCM at %s\n", url.c_str());
    return 3;
  }
  b.lcm = &lcm;
  b.lastModelWall = framework::wallMicros();
  b.lastModelUtime = b.lastModelWall;
  infrastructure::RawSubscriptions subscriptions(lcm);
  subscriptions.subscribe(modelChannel, [&b](const uint8_t* data, std::size_t size, const char*) { b.onModel(data, size); });
  std::fprintf(stderr, "behaviour: listening on %s (%s -> %s)\n", url.c_str(), modelChannel.c_str(), b.statusChannel.c_str());
  while(!processes::stopRequested())
  {
    if(lcm.handleTimeout(staleMs) < 0)
    {
      if(processes::stopRequested())
        break;  // the stop signal interrupted the wait
      if(errno == EINTR)
        continue;  // another signal: wait again
      std::fprintf(stderr, "behaviour: LCM receive failed\n");
      return 3;
    }
    const int64_t wall = framework::wallMicros();
    if(wall - b.lastModelWall >= int64_t(staleMs) * 1000)
    {
      BallModel none;  // no model for a while: decide on "ball unknown"
      none.lost = true;
      b.run(b.lastModelUtime + (wall - b.lastModelWall), none);
      b.lastModelUtime += wall - b.lastModelWall;
      b.lastModelWall = wall;
    }
  }
  std::fprintf(stderr, "behaviour: stopped\n");
  return 0;
}
