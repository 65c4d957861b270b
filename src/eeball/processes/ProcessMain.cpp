#include "eeball/processes/ProcessMain.h"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <string>

#include "eeball/commandline/CommandLine.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/DataPaths.h"

namespace eeball::processes
{
namespace
{
std::atomic<bool> stopFlag{false};
void onSignal(int) { stopFlag = true; }
} // namespace

Options parseOptions(int argc, char** argv, const std::string& process, const std::string& defaultConfig,
                     const std::vector<IntegerOption>& extraOptions)
{
  namespace cl = eeball::commandline;
  Options o;
  const eeball::framework::ConfigOverlays fromEnvironment = eeball::framework::configOverlays();
  o.robot = fromEnvironment.robot;
  o.location = fromEnvironment.location;
  std::string usage = "[--config FILE] [--url LCM_URL] [--robot NAME] [--location NAME] [--print-graph]";
  for(const IntegerOption& e : extraOptions)
    usage += " [" + e.name + " N]";
  cl::CommandLine cmd(process, "", usage);
  CLI::App& app = cmd.app();
  app.footer("The data root is $EEBALL_DATA_DIR, else <prefix>/share/eeball of an installed binary, else the source\n"
             "tree it was built from; relative model paths in the config are taken from it. A robot's and a\n"
             "location's files override the base configuration (docs/configuration.md).");
  app.add_option("--config", o.config, "module graph and parameters (default: <data root>/" + defaultConfig + ")")
      ->type_name("FILE");
  app.add_option("--url", o.url, "overrides [process] lcm_url of the config")->type_name("LCM_URL");
  app.add_option("--robot", o.robot,
                 "this robot's overlays, config/robots/NAME/ (default $EEBALL_ROBOT; none when unset)")
      ->type_name("NAME");
  app.add_option("--location", o.location,
                 "this location's overlays, config/locations/NAME/ (default $EEBALL_LOCATION; none when unset)")
      ->type_name("NAME");
  app.add_flag("--print-graph", o.printGraph,
               "print the module order, representations and parameters (with the file that set each), then exit");
  std::vector<long long> values(extraOptions.size());
  std::vector<CLI::Option*> given;
  for(std::size_t i = 0; i < extraOptions.size(); ++i)
    given.push_back(app.add_option(extraOptions[i].name, values[i], extraOptions[i].help)
                        ->check(cl::integerIn(extraOptions[i].lo, extraOptions[i].hi))
                        ->type_name("N"));
  if(const auto exit = cmd.parse(argc, argv))
    std::exit(*exit);
  for(std::size_t i = 0; i < extraOptions.size(); ++i)
    if(given[i]->count())
      o.integers[extraOptions[i].name] = values[i];
  try
  {
    eeball::framework::setConfigOverlays({o.robot, o.location});
    if(o.config.empty())
      o.config = eeball::framework::dataPath(defaultConfig);
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "%s: %s\n", process.c_str(), e.what());
    std::exit(cl::usageExit);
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
