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

#include "eeball/framework/ModuleManager.h"

namespace eeball::processes
{
struct Options
{
  std::string config;
  std::string url;            ///< overrides [process] lcm_url
  bool printGraph = false;
  std::map<std::string, std::string> extra;  ///< process-specific "--name value" options
};

/// Parses --config, --url, --print-graph, --help and the given extra valued options; exits on errors.
Options parseOptions(int argc, char** argv, const std::string& process, const std::string& defaultConfig,
                     const std::set<std::string>& extraOptions = {});

/// SIGINT/SIGTERM set the flag returned by stopRequested().
void installStopHandlers();
bool stopRequested();
void requestStop();

/// Runs the calling thread under SCHED_FIFO at `priority` (1..99), so that other processes' threads
/// (a publisher, localization, a logger) never delay a frame half-way. Returns "" on success, else why
/// not (typically: no CAP_SYS_NICE and RLIMIT_RTPRIO 0); the thread then stays as it was.
std::string setRealtimePriority(int priority);
} // namespace eeball::processes
