// Framework tests: module ordering, USES, external inputs, parameter loading and
// every configuration error the ModuleManager reports. Each case is its own ctest.
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "../common/Check.h"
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
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"order", testOrder},         {"cycle", testCycle},           {"missing_provider", testMissingProvider},
      {"unknown_module", testUnknownModule}, {"unknown_representation", testUnknownRepresentation},
      {"duplicate_provider", testDuplicateProvider}, {"parameters", testParameters}, {"external", testExternal}};
  return testing_support::runCases(argc, argv, cases);
}
