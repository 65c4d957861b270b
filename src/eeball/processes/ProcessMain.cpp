#include "eeball/processes/ProcessMain.h"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <string>

#include "eeball/framework/DataPaths.h"

namespace eeball::processes
{
namespace
{
std::atomic<bool> stopFlag{false};
void onSignal(int) { stopFlag = true; }
} // namespace

Options parseOptions(int argc, char** argv, const std::string& process, const std::string& defaultConfig,
                     const std::set<std::string>& extraOptions)
{
  Options o;
  bool configGiven = false;
  auto usage = [&] {
    std::string extra;
    for(const std::string& e : extraOptions)
      extra += " [" + e + " VALUE]";
    return "usage: " + process + " [--config FILE] [--url LCM_URL] [--print-graph]" + extra +
           "\n  --config FILE   module graph and parameters (default: <data root>/" + defaultConfig +
           ")\n  --url LCM_URL   overrides [process] lcm_url of the config"
           "\n  --print-graph   print the module order, representations and parameters, then exit"
           "\nThe data root is $EEBALL_DATA_DIR, else <prefix>/share/eeball of an installed binary, else the source"
           "\ntree it was built from; relative model paths in the config are taken from it.\n";
  };
  for(int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&] {
      if(i + 1 >= argc)
      {
        std::fprintf(stderr, "%s: %s needs a value\n%s", process.c_str(), a.c_str(), usage().c_str());
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    if(a == "--config")
    {
      o.config = value();
      configGiven = true;
    }
    else if(a == "--url")
      o.url = value();
    else if(a == "--print-graph")
      o.printGraph = true;
    else if(extraOptions.count(a))
      o.extra[a] = value();
    else if(a == "-h" || a == "--help")
    {
      std::printf("%s", usage().c_str());
      std::exit(0);
    }
    else
    {
      std::fprintf(stderr, "%s: unknown argument '%s'\n%s", process.c_str(), a.c_str(), usage().c_str());
      std::exit(2);
    }
  }
  if(!configGiven)
  {
    try
    {
      o.config = eeball::framework::dataPath(defaultConfig);
    }
    catch(const std::exception& e)
    {
      std::fprintf(stderr, "%s: %s\n", process.c_str(), e.what());
      std::exit(2);
    }
  }
  return o;
}

void installStopHandlers()
{
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

bool stopRequested() { return stopFlag; }
void requestStop() { stopFlag = true; }

std::string setRealtimePriority(int priority)
{
  if(priority < 1 || priority > 99)
    return "priority " + std::to_string(priority) + " outside 1..99";
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  return err ? std::string(std::strerror(err)) : std::string();
}
} // namespace eeball::processes
