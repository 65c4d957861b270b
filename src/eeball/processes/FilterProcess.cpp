#include "eeball/processes/FilterProcess.h"

#include <cerrno>
#include <cstdio>

#include "eeball/framework/Stopwatch.h"
#include "eeball/infrastructure/RawSubscription.h"
#include "eeball/processes/ProcessConfig.h"
#include "eeball/processes/ProcessMain.h"

namespace eeball::processes
{
int FilterProcess::run(int argc, char** argv, const FilterProcessSpec& spec)
{
  const Options options = parseOptions(argc, argv, spec.name, spec.defaultConfig);
  const char* name = spec.name.c_str();
  std::unique_ptr<eeball::framework::ModuleManager> modules;
  std::string url, inChannel, outChannel;
  int idleMs = spec.idleDefault;
  try
  {
    const toml::table config = eeball::framework::parseConfigFile(options.config);
    ProcessSection process(options.config, config);
    url = process.get<std::string>("lcm_url", "udpm://239.255.76.67:7667?ttl=0");
    inChannel = process.get<std::string>(spec.inputKey, spec.inputDefault);
    outChannel = process.get<std::string>(spec.outputKey, spec.outputDefault);
    idleMs = process.get<int>(spec.idleKey, spec.idleDefault, true, 5, 60000);
    configure(process);
    process.rejectUnknownKeys();
    std::set<std::string> external{spec.external};
    external.insert(spec.moreExternal.begin(), spec.moreExternal.end());
    modules = std::make_unique<eeball::framework::ModuleManager>(options.config, config, external);
    if(!modules->hasProvider(spec.result))
      throw eeball::framework::ConfigError(options.config + ": [providers] must choose a provider for " + spec.result);
    bind(*modules);
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  }
  if(!options.url.empty())
    url = options.url;
  if(options.printGraph)
  {
    std::printf("%s", modules->describe().c_str());
    return 0;
  }
  installStopHandlers();
  lcm::LCM lcm(url);
  if(!lcm.good())
  {
    std::fprintf(stderr, "%s: cannot open LCM at %s\n", name, url.c_str());
    return 3;
  }
  int64_t lastRunWall = eeball::framework::wallMicros();
  int64_t undecodable = 0;
  auto runAndPublish = [&] {
    modules->runFrame();
    publish(lcm, outChannel);
    lastRunWall = eeball::framework::wallMicros();
  };
  eeball::infrastructure::RawSubscriptions subscriptions(lcm);
  const bool subscribed = subscriptions.subscribe(inChannel, [&](const uint8_t* data, std::size_t size, const char*) {
    if(onMessage(data, size, eeball::framework::wallMicros()))
      runAndPublish();
    else if(++undecodable % 100 == 1)
      std::fprintf(stderr, "%s: %lld undecodable messages on %s\n", name, static_cast<long long>(undecodable),
                   inChannel.c_str());
  });
  if(subscribed && !subscribeMore(subscriptions))
    return 3;  // it said which channel
  if(!subscribed)
  {
    std::fprintf(stderr, "%s: cannot subscribe to %s\n", name, inChannel.c_str());
    return 3;
  }
  std::fprintf(stderr, "%s: listening on %s (%s -> %s)\n", name, url.c_str(), inChannel.c_str(), outChannel.c_str());
  while(!stopRequested())
  {
    if(lcm.handleTimeout(idleMs) < 0)
    {
      if(stopRequested())
        break;  // the stop signal interrupted the wait
      if(errno == EINTR)
        continue;  // another signal: wait again
      std::fprintf(stderr, "%s: LCM receive failed\n", name);
      return 3;
    }
    const int64_t wall = eeball::framework::wallMicros();
    if(wall - lastRunWall >= int64_t(idleMs) * 1000)
    {
      onIdle(wall);
      runAndPublish();
    }
  }
  onStop();
  std::fprintf(stderr, "%s: stopped\n", name);
  return 0;
}
} // namespace eeball::processes
