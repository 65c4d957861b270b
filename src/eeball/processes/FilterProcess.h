#pragma once
// The shape of the localization and behaviour processes: messages on one
// channel are decoded into an input representation, the module graph runs, and
// its result is published on another channel; when no message came for a
// while, the graph runs on an idle tick (so timeouts fire without input).
#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <vector>

#include "eeball/framework/ModuleManager.h"
#include "eeball/processes/ProcessConfig.h"

namespace eeball::infrastructure
{
class RawSubscriptions;
}

namespace eeball::processes
{
struct FilterProcessSpec
{
  std::string name;           ///< "localization"
  std::string defaultConfig;  ///< "config/localization.modules.toml"
  std::string inputKey, inputDefault;    ///< [process] key and default of the input channel
  std::string outputKey, outputDefault;  ///< ... of the output channel
  std::string idleKey;        ///< [process] key of the idle period in ms
  int idleDefault = 100;
  std::string external;       ///< the representation the process writes before each run
  std::string result;         ///< the representation that must have a provider
  std::vector<std::string> moreExternal = {};  ///< further representations the process writes
};

class FilterProcess
{
public:
  virtual ~FilterProcess() = default;
  /// Parses options and config, builds the graph, then runs until SIGINT/SIGTERM. Returns the exit code.
  int run(int argc, char** argv, const FilterProcessSpec& spec);

protected:
  /// Called once the graph is built: take the representations the process reads and writes.
  virtual void bind(eeball::framework::ModuleManager& modules) = 0;
  /// Decodes a message into the input representation; false for an undecodable one (it is counted).
  virtual bool onMessage(const uint8_t* data, std::size_t size, int64_t wallNow) = 0;
  /// Fills the input representation for a run without a message.
  virtual void onIdle(int64_t wallNow) = 0;
  /// Publishes the graph's result.
  virtual void publish(lcm::LCM& lcm, const std::string& channel) = 0;
  /// Reads process-specific [process] settings (before unknown keys are rejected).
  virtual void configure(ProcessSection&) {}
  /// Subscribes to further channels whose messages only update inputs (the graph does not run
  /// on them); false when a subscription failed.
  virtual bool subscribeMore(eeball::infrastructure::RawSubscriptions&) { return true; }
  /// Called once when the process stops (e.g. to report counters).
  virtual void onStop() {}
};
} // namespace eeball::processes
