// Framework tests: module ordering, USES, external inputs, parameter loading and
// every configuration error the ModuleManager reports. Each case is its own ctest.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "../common/Check.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/Module.h"
#include "eeball/framework/ModuleManager.h"

struct RepA { int value = 0; };
struct RepB { int value = 0; };
struct RepC { int value = 0; };
struct RepD { int value = 0; };
struct RepX { int value = 0; };
struct RepY { int value = 0; };
struct ExtInput { int value = 0; };

MODULE(ProviderA,
  PROVIDES(RepA),
  PARAMETER(int, gain, 3, 1, 10),
  PARAMETER(double, scale, 0.5, 0.0, 1.0),
  PARAMETER(bool, enabled, true),
  PARAMETER(std::string, label, "plain"));
class ProviderA : public ProviderABase
{
  int frame = 0;
  void update(RepA& a) override { a.value = enabled ? gain * ++frame : -1; }
public:
  int gainValue() const { return gain; }
  double scaleValue() const { return scale; }
};
MAKE_MODULE(ProviderA)

MODULE(ProviderB, REQUIRES(RepA), PROVIDES(RepB));
class ProviderB : public ProviderBBase { void update(RepB& b) override { b.value = theRepA.value * 2; } };
MAKE_MODULE(ProviderB)

// USES(RepD): reads last frame's RepD, which ProviderD computes from RepC -- no cycle.
MODULE(ProviderC, REQUIRES(RepB), USES(RepD), PROVIDES(RepC));
class ProviderC : public ProviderCBase { void update(RepC& c) override { c.value = theRepB.value + 1000 * theRepD.value; } };
MAKE_MODULE(ProviderC)

MODULE(ProviderD, REQUIRES(RepC), PROVIDES(RepD));
class ProviderD : public ProviderDBase { void update(RepD& d) override { d.value = theRepC.value > 0 ? 1 : 0; } };
MAKE_MODULE(ProviderD)

MODULE(CycleX, REQUIRES(RepY), PROVIDES(RepX));
class CycleX : public CycleXBase { void update(RepX&) override {} };
MAKE_MODULE(CycleX)

MODULE(CycleY, REQUIRES(RepX), PROVIDES(RepY));
class CycleY : public CycleYBase { void update(RepY&) override {} };
MAKE_MODULE(CycleY)

MODULE(FromExternal, REQUIRES(ExtInput), PROVIDES(RepX));
class FromExternal : public FromExternalBase { void update(RepX& x) override { x.value = theExtInput.value + 1; } };
MAKE_MODULE(FromExternal)

namespace
{
std::string writeConfig(const std::string& name, const std::string& text)
{
  const std::string path = std::string(TEST_TMP_DIR) + "/" + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

const char* kChain = R"([providers]
RepC = "ProviderC"
RepD = "ProviderD"
RepB = "ProviderB"
RepA = "ProviderA"
)";

void testOrder()
{
  eeball::framework::ModuleManager mm(writeConfig("order", kChain));
  const auto order = mm.order();
  CHECK(order.size() == 4);
  CHECK((order == std::vector<std::string>{"ProviderA", "ProviderB", "ProviderC", "ProviderD"}));
  mm.runFrame();
  auto& bb = mm.blackboard();
  CHECK(bb.get<RepA>("RepA").value == 3);
  CHECK(bb.get<RepB>("RepB").value == 6);
  CHECK(bb.get<RepC>("RepC").value == 6);  // RepD was still 0 (USES sees the previous frame)
  CHECK(bb.get<RepD>("RepD").value == 1);
  mm.runFrame();
  CHECK(bb.get<RepC>("RepC").value == 12 + 1000);  // now the previous frame's RepD = 1
  CHECK(mm.timing().moduleNames.size() == 4);
  CHECK(mm.timing().moduleMicros.size() == 4);
  CHECK(mm.timing().totalMicros >= 0.0);
  CHECK(mm.describe().find("ProviderB\n      requires: RepA") != std::string::npos);
}

void testCycle()
{
  const std::string path = writeConfig("cycle", "[providers]\nRepX = \"CycleX\"\nRepY = \"CycleY\"\n");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(path), "cycle.toml", "cycle in the module graph", "CycleX -> CycleY -> CycleX");
}

void testMissingProvider()
{
  const std::string path = writeConfig("missing", "[providers]\nRepB = \"ProviderB\"\n");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(path), "missing.toml", "RepA is required by ProviderB but has no provider");
}

void testUnknownModule()
{
  const std::string path = writeConfig("unknown_module", "# comment\n[providers]\nRepA = \"ProviderZ\"\n");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(path), "unknown_module.toml:3:", "unknown module 'ProviderZ'", "ProviderA");
}

void testUnknownRepresentation()
{
  const std::string path = writeConfig("unknown_rep", "[providers]\nRepQ = \"ProviderA\"\n");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(path), "unknown_rep.toml:2:", "unknown representation 'RepQ'");
  const std::string wrong = writeConfig("wrong_provider", "[providers]\nRepB = \"ProviderA\"\n");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(wrong), "wrong_provider.toml:2:", "module 'ProviderA' does not provide RepB");
}

void testDuplicateProvider()
{
  // TOML forbids a key twice in one table: the second provider for RepA is a syntax error with its line.
  const std::string path = writeConfig("duplicate", "[providers]\nRepA = \"ProviderA\"\nRepA = \"ProviderA\"\n");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(path), "duplicate.toml:3:", "syntax error");
}

void testParameters()
{
  {
    eeball::framework::ModuleManager mm(writeConfig("defaults", "[providers]\nRepA = \"ProviderA\"\n"));
    mm.runFrame();
    CHECK(mm.blackboard().get<RepA>("RepA").value == 3);
  }
  {
    eeball::framework::ModuleManager mm(writeConfig("override", "[providers]\nRepA = \"ProviderA\"\n"
                                                        "[parameters.ProviderA]\ngain = 7\nscale = 1\nlabel = \"x\"\n"));
    mm.runFrame();
    CHECK(mm.blackboard().get<RepA>("RepA").value == 7);
    CHECK(mm.describe().find("param scale = 1") != std::string::npos);
  }
  auto bad = [](const std::string& name, const std::string& params) {
    return writeConfig(name, "[providers]\nRepA = \"ProviderA\"\n[parameters.ProviderA]\n" + params);
  };
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(bad("p_range", "gain = 11\n")), "p_range.toml:4:", "ProviderA.gain must be in [1, 10], got 11");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(bad("p_type", "gain = \"three\"\n")), "p_type.toml:4:", "ProviderA.gain must be an integer");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(bad("p_real", "scale = 1.5\n")), "p_real.toml:4:", "ProviderA.scale must be in [0, 1], got 1.5");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(bad("p_bool", "enabled = 1\n")), "p_bool.toml:4:", "must be true or false");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(bad("p_unknown", "gian = 3\n")), "p_unknown.toml:4:", "unknown parameter 'gian' of module ProviderA", "gain");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(bad("p_syntax", "gain = = 3\n")), "p_syntax.toml:4:", "syntax error");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(writeConfig("p_module", "[providers]\nRepA = \"ProviderA\"\n[parameters.Nobody]\nx = 1\n")),
                    "p_module.toml:", "[parameters.Nobody]: unknown module");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm("/nonexistent/dir/none.toml"), "/nonexistent/dir/none.toml", "cannot open");
  // Non-ASCII is fine in comments and strings, an error elsewhere (toml++ 3.3 has undefined behaviour there).
  {
    eeball::framework::ModuleManager mm(writeConfig("utf8_ok", "# Zeit in µs\n[providers]\nRepA = \"ProviderA\"\n"
                                                       "[parameters.ProviderA]\nlabel = \"Ballgröße\" # ok\n"));
    CHECK(mm.describe().find("Ballgröße") != std::string::npos);
  }
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(writeConfig("utf8_bad", "[providers]\nRepA = \"ProviderA\"\n\xc6\x98\n")),
                    "utf8_bad.toml:3:1:", "non-ASCII character outside a comment or string");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(writeConfig("no_providers", "[parameters]\n")), "no_providers.toml", "missing table [providers]");
}

void testExternal()
{
  const std::string path = writeConfig("external", "[providers]\nRepX = \"FromExternal\"\n");
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(path), "ExtInput is required by FromExternal but has no provider");
  eeball::framework::ModuleManager mm(path, {"ExtInput"});
  mm.blackboard().get<ExtInput>("ExtInput").value = 41;
  mm.runFrame();
  CHECK(mm.blackboard().get<RepX>("RepX").value == 42);
  // Two managers are independent blackboards (one per camera in the perception process).
  eeball::framework::ModuleManager other(path, {"ExtInput"});
  other.runFrame();
  CHECK(other.blackboard().get<RepX>("RepX").value == 1);
  CHECK(mm.blackboard().get<RepX>("RepX").value == 42);
}
// ---------------------------------------------------------------------------
// Configuration layers: extends, robot and location overlays (docs/configuration.md).
// ---------------------------------------------------------------------------
/// The line of text that contains fragment ("" if none).
std::string lineWith(const std::string& text, const std::string& fragment)
{
  const auto at = text.find(fragment);
  if(at == std::string::npos)
    return "";
  const auto begin = text.rfind('\n', at) + 1;
  return text.substr(begin, text.find('\n', at) - begin);
}

/// A data root of its own under TEST_TMP_DIR/<name>: config/ with the given files.
std::string dataRoot(const std::string& name, const std::vector<std::pair<std::string, std::string>>& files)
{
  namespace fs = std::filesystem;
  const fs::path root = fs::path(TEST_TMP_DIR) / name;
  fs::remove_all(root);
  for(const auto& [path, text] : files)
  {
    fs::create_directories((root / "config" / path).parent_path());
    std::ofstream(root / "config" / path) << text;
  }
  return root.string();
}

void testExtends()
{
  const std::string root = dataRoot("extends", {{"base.toml", "[providers]\nRepA = \"ProviderA\"\n[parameters.ProviderA]\ngain = 4\nlabel = \"base\"\n"},
                                                {"sub/more.toml", "extends = \"../base.toml\"\n[parameters.ProviderA]\ngain = 6\n"},
                                                {"most.toml", "extends = \"sub/more.toml\"\n[parameters.ProviderA]\nscale = 0.25\n"},
                                                {"loop_a.toml", "extends = \"loop_b.toml\"\n"},
                                                {"loop_b.toml", "extends = \"loop_a.toml\"\n"},
                                                {"bad.toml", "extends = \"base.toml\"\n[parameters.ProviderA]\ngain = 40\n"}});
  const std::string most = root + "/config/most.toml";
  const auto layers = eeball::framework::configLayers(most);
  CHECK(layers.size() == 3);
  CHECK(layers.size() == 3 && layers[0].find("base.toml") != std::string::npos && layers[2] == most);
  eeball::framework::ModuleManager mm(most);
  mm.runFrame();
  CHECK(mm.blackboard().get<RepA>("RepA").value == 6);  // gain from the middle layer
  const std::string d = mm.describe();
  CHECK(d.find("param gain = 6  (int, default 3)  set in " + root + "/config/sub/more.toml:3:8") != std::string::npos);
  CHECK(d.find("param scale = 0.25  (double, default 0.5)  set in " + most + ":3:9") != std::string::npos);
  CHECK(lineWith(d, "param label = ").find("set in " + root + "/config/base.toml:5:9") != std::string::npos);
  CHECK(d.find("provider of RepA set in " + root + "/config/base.toml:2:8") != std::string::npos);
  CHECK(d.find("layers, lowest first") != std::string::npos);
  // an error in a layer names that layer's file and line
  CHECK_THROWS_WITH(eeball::framework::ModuleManager bad(root + "/config/bad.toml"), "bad.toml:3:", "ProviderA.gain must be in [1, 10]");
  CHECK_THROWS_WITH(eeball::framework::parseConfigFile(root + "/config/loop_a.toml"), "extends cycle");
  CHECK_THROWS_WITH(eeball::framework::parseConfigFile(writeConfig("extends_missing", "extends = \"nowhere.toml\"\n")),
                    "nowhere.toml", "cannot open");
  CHECK_THROWS_WITH(eeball::framework::parseConfigFile(writeConfig("extends_type", "extends = 3\n")), "extends_type.toml:1:",
                    "extends must name a file");
}

void testRobotAndLocation()
{
  const std::string root = dataRoot("overlays", {{"p.toml", "[providers]\nRepA = \"ProviderA\"\n[parameters.ProviderA]\ngain = 4\nscale = 0.5\n"},
                                                 {"robots/nao-a/p.toml", "[parameters.ProviderA]\ngain = 7\n"},
                                                 {"robots/nao-b/p.toml", "[parameters.ProviderA]\ngain = 9\nscale = 0.75\n"},
                                                 {"locations/hall/p.toml", "[parameters.ProviderA]\ngain = 2\nscale = 0.125\n"},
                                                 {"robots/broken/p.toml", "[parameters.ProviderA]\ngain = 0\n"}});
  setenv("EEBALL_DATA_DIR", root.c_str(), 1);
  const std::string file = root + "/config/p.toml";
  auto gainOf = [&](const std::string& robot, const std::string& location) {
    eeball::framework::setConfigOverlays({robot, location});
    eeball::framework::ModuleManager mm(file);
    mm.runFrame();
    return mm.blackboard().get<RepA>("RepA").value;
  };
  CHECK(gainOf("", "") == 4);
  CHECK(gainOf("nao-a", "") == 7);
  CHECK(gainOf("nao-b", "") == 9);   // two robots, one data root
  CHECK(gainOf("", "hall") == 2);
  CHECK(gainOf("nao-a", "hall") == 7);  // the robot's layer is above the location's
  {
    eeball::framework::setConfigOverlays({"nao-a", "hall"});
    eeball::framework::ModuleManager mm(file);
    const std::string d = mm.describe();
    CHECK(d.find("param gain = 7  (int, default 3)  set in " + root + "/config/robots/nao-a/p.toml:2:8") != std::string::npos);
    CHECK(d.find("param scale = 0.125  (double, default 0.5)  set in " + root + "/config/locations/hall/p.toml:3:9") !=
          std::string::npos);
    CHECK(eeball::framework::configLayers(file).size() == 3);
  }
  eeball::framework::setConfigOverlays({"broken", ""});
  CHECK_THROWS_WITH(eeball::framework::ModuleManager mm(file), "robots/broken/p.toml:2:", "ProviderA.gain must be in [1, 10]");
  // a file outside the data root's config/ has no overlays
  eeball::framework::setConfigOverlays({"nao-b", "hall"});
  CHECK(eeball::framework::configLayers(writeConfig("outside", "[providers]\nRepA = \"ProviderA\"\n")).size() == 1);
  CHECK_THROWS_WITH(eeball::framework::setConfigOverlays({"nao-c", ""}), "unknown robot 'nao-c'", "known: broken, nao-a, nao-b");
  CHECK_THROWS_WITH(eeball::framework::setConfigOverlays({"", "../robots"}), "must be a plain name");
  CHECK_THROWS_WITH(eeball::framework::setConfigOverlays({"", "gym"}), "unknown location 'gym'", "known: hall");
  eeball::framework::setConfigOverlays({"", ""});
  unsetenv("EEBALL_DATA_DIR");
}
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"order", testOrder},         {"cycle", testCycle},           {"missing_provider", testMissingProvider},
      {"unknown_module", testUnknownModule}, {"unknown_representation", testUnknownRepresentation},
      {"duplicate_provider", testDuplicateProvider}, {"parameters", testParameters}, {"external", testExternal},
      {"extends", testExtends}, {"robot_and_location", testRobotAndLocation}};
  return testing_support::runCases(argc, argv, cases);
}
