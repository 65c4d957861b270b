#pragma once
// Builds a process's module graph from its config file and runs it per frame.
//
// The config names, for every representation, the module that provides it:
//
//   [providers]
//   Image = "ImageReceiver"
//   BallPercept = "EarlyExitBallDetector"
//
//   [parameters.EarlyExitBallDetector]
//   acceptThreshold = 0.9
//
// The manager instantiates the chosen modules on its own blackboard, checks
// that every REQUIRES has a provider, orders the modules topologically (USES
// adds no edge), and times every module's updates. Problems are ConfigErrors
// naming the file and line: unknown modules or representations, a module that
// does not provide what it is chosen for, missing providers, cycles, and
// unknown, mistyped or out-of-range parameters.
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "eeball/framework/Blackboard.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/Module.h"
#include "eeball/representations/FrameTiming.h"

namespace eeball::framework
{
class ModuleManager
{
public:
  /// @param configPath  the process's modules file (for messages and parsing)
  /// @param external    representations the process itself writes before each frame
  ModuleManager(const std::string& configPath, const std::set<std::string>& external = {});
  /// Same, from an already parsed table (the process may read other sections).
  ModuleManager(const std::string& configPath, const toml::table& config,
                const std::set<std::string>& external = {});

  /// Runs every module once, in order; fills FrameTiming.
  void runFrame();

  Blackboard& blackboard() { return blackboard_; }
  const FrameTiming& timing() const { return *timing_; }
  /// Whether the config chose a provider for this representation.
  bool hasProvider(const std::string& representation) const { return provided_.count(representation) != 0; }
  /// Module names in execution order.
  std::vector<std::string> order() const;
  /// Human-readable graph: order, what each module requires and provides, parameters.
  std::string describe() const;

private:
  struct Instance
  {
    const ModuleInfo* info = nullptr;
    std::unique_ptr<Module> module;
    std::vector<std::size_t> updaters;  ///< indices into info->updaters chosen by the config
    std::map<std::string, std::string> setIn;  ///< provided representation or parameter -> file:line:column that chose it
  };
  void build(const toml::table& config, const std::set<std::string>& external);

  std::string file_;
  Blackboard blackboard_;
  std::vector<Instance> instances_;  ///< in execution order
  std::set<std::string> provided_;
  FrameTiming* timing_ = nullptr;
};
} // namespace eeball::framework
