// libFuzzer target: arbitrary text as a process config file, through the TOML
// parser (eeball::framework::parseConfigText, as the processes use it) and the ModuleManager's checks (providers, graph, parameters) with
// every module this binary registers. Errors must be ConfigErrors, never crashes.
#include <cstdint>
#include <string>
#include <string_view>

#include "eeball/framework/ModuleManager.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try
  {
    const toml::table table = eeball::framework::parseConfigText(text, "fuzz.toml");
    eeball::framework::ModuleManager mm("fuzz.toml", table, {"IncomingImage", "BallPerceptInput", "RobotOdometry", "BehaviourInput"});
    mm.runFrame();
  }
  catch(const eeball::framework::ConfigError&)
  {
  }
  catch(const std::invalid_argument&)  // e.g. a module rejecting a parameter combination in init()
  {
  }
  return 0;
}
