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
} // namespace eeball::processes
