#pragma once
// What every process's main() shares: the standard options, stop signals, and
// loading the module graph so that a bad file stops the process before it
// subscribes to anything.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "eeball/framework/ModuleManager.h"

namespace eeball::processes
{
/// A process-specific option with an integer value in [lo, hi] (e.g. perception's --max-frames).
struct IntegerOption
{
  std::string name;  ///< "--max-frames"
  std::string help;
  long long lo, hi;
};

struct Options
{
  std::string config;
  std::string url;            ///< overrides [process] lcm_url
  bool printGraph = false;
  std::string robot;          ///< --robot, else $EEBALL_ROBOT: its overlays config/robots/<robot>/...
  std::string location;       ///< --location, else $EEBALL_LOCATION: config/locations/<location>/...
  std::map<std::string, long long> integers;  ///< the IntegerOptions given, by name
};

/// Parses --config, --url, --print-graph, --robot, --location, --help and the given extra options
/// (docs/architecture.md, "Command lines"), sets the config overlays; prints and exits (2) on a usage
/// error, prints the help and exits (0) on --help.
Options parseOptions(int argc, char** argv, const std::string& process, const std::string& defaultConfig,
                     const std::vector<IntegerOption>& extraOptions = {});

/// SIGINT/SIGTERM set the flag returned by stopRequested().
void installStopHandlers();
bool stopRequested();
void requestStop();

/// Runs the calling thread under SCHED_FIFO at `priority` (1..99), so that other processes' threads
/// (a publisher, localization, a logger) never delay a frame half-way. Returns "" on success, else why
/// not (typically: no CAP_SYS_NICE and RLIMIT_RTPRIO 0); the thread then stays as it was.
std::string setRealtimePriority(int priority);
} // namespace eeball::processes
