// The localization process: ball percepts of both cameras in (BALL_PERCEPT),
// the filtered ball model out (BALL_MODEL) after every percept and, while no
// percepts come, on a timer so that the model's timeout fires.
//
//   build/bin/localization [--config config/localization.modules.toml] [--url URL] [--print-graph]
#include <cerrno>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>

#include "framework/Stopwatch.h"
#include "infrastructure/MessageConversion.h"
#include "infrastructure/RawSubscription.h"
#include "processes/ProcessConfig.h"
#include "processes/ProcessMain.h"
#include "representations/BallModel.h"
#include "representations/BallPerceptInput.h"

namespace
{
struct Localization
{
  std::unique_ptr<framework::ModuleManager> modules;
  BallPerceptInput* input = nullptr;
  const BallModel* model = nullptr;
  lcm::LCM* lcm = nullptr;
  std::string modelChannel;
  int64_t lastPerceptUtime = 0;   ///< the percept clock (image capture time)
  int64_t lastPerceptWall = 0;    ///< wall clock when it arrived
  int64_t rejected = 0;

  void run(int64_t now, const BallPercept* percept)
  {
    input->now = now;
    input->hasPercept = percept != nullptr;
    if(percept)
      input->percept = *percept;
    modules->runFrame();
    const spl::ball_model_t msg = infrastructure::toMessage(*model);
    lcm->publish(modelChannel, &msg);
  }

  void onPercept(const uint8_t* data, std::size_t size)
  {
    spl::ball_percept_t m;
    if(!infrastructure::decodeFixed(data, size, m))
    {
      if(++rejected % 100 == 1)
        std::fprintf(stderr, "localization: %lld undecodable messages on the percept channel\n", static_cast<long long>(rejected));
      return;
    }
    const BallPercept p = infrastructure::fromMessage(m);
    lastPerceptUtime = std::max(lastPerceptUtime, p.utime);
    lastPerceptWall = framework::wallMicros();
    run(p.utime, &p);
  }

  /// Time on the percept clock, advanced by wall time since the last percept (works for replayed logs too).
  int64_t now() const { return lastPerceptUtime + (framework::wallMicros() - lastPerceptWall); }
};
} // namespace

int main(int argc, char** argv)
{
  const processes::Options options = processes::parseOptions(argc, argv, "localization", "config/localization.modules.toml");
  Localization loc;
  std::string url, perceptChannel;
  int tickMs = 100;
  try
  {
    const toml::table config = framework::parseConfigFile(options.config);
    processes::ProcessSection process(options.config, config);
    url = process.get<std::string>("lcm_url", "udpm://239.255.76.67:7667?ttl=0");
    perceptChannel = process.get<std::string>("percept_channel", "BALL_PERCEPT");
    loc.modelChannel = process.get<std::string>("model_channel", "BALL_MODEL");
    tickMs = process.get<int>("tick_ms", 100, true, 5, 10000);
    process.rejectUnknownKeys();
    loc.modules = std::make_unique<framework::ModuleManager>(options.config, config, std::set<std::string>{"BallPerceptInput"});
    if(!loc.modules->hasProvider("BallModel"))
      throw framework::ConfigError(options.config + ": [providers] must choose a provider for BallModel");
    loc.input = &loc.modules->blackboard().get<BallPerceptInput>("BallPerceptInput");
    loc.model = &loc.modules->blackboard().get<BallModel>("BallModel");
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "localization: %s\n", e.what());
    return 2;
  }
  if(!options.url.empty())
    url = options.url;
  if(options.printGraph)
  {
    std::printf("%s", loc.modules->describe().c_str());
    return 0;
  }
  processes::installStopHandlers();
  lcm::LCM lcm(url);
  if(!lcm.good())
  {
    std::fprintf(stderr, "localization: cannot open LCM at %s\n", url.c_str());
    return 3;
  }
  loc.lcm = &lcm;
  loc.lastPerceptWall = framework::wallMicros();
  loc.lastPerceptUtime = loc.lastPerceptWall;
  infrastructure::RawSubscriptions subscriptions(lcm);
  subscriptions.subscribe(perceptChannel, [&loc](const uint8_t* data, std::size_t size, const char*) { loc.onPercept(data, size); });
  std::fprintf(stderr, "localization: listening on %s (%s -> %s)\n", url.c_str(), perceptChannel.c_str(), loc.modelChannel.c_str());
  int64_t lastUpdateWall = framework::wallMicros();
  while(!processes::stopRequested())
  {
    const int64_t before = loc.lastPerceptWall;
    if(lcm.handleTimeout(tickMs) < 0)
    {
      if(processes::stopRequested())
        break;  // the stop signal interrupted the wait
      if(errno == EINTR)
        continue;  // another signal: wait again
      std::fprintf(stderr, "localization: LCM receive failed\n");
      return 3;
    }
    const int64_t wall = framework::wallMicros();
    if(loc.lastPerceptWall != before)
      lastUpdateWall = wall;
    else if(wall - lastUpdateWall >= int64_t(tickMs) * 1000)
    {
      loc.run(loc.now(), nullptr);  // no percept for a tick: predict, maybe time out
      lastUpdateWall = wall;
    }
  }
  std::fprintf(stderr, "localization: stopped\n");
  return 0;
}
