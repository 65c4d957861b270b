// The framework modules: registered, their parameters exactly the params structs' fields
// (defaults and ranges), a config overrides them, and a frame through the
// ModuleManager gives the same candidates and patches as CandidatePipeline.
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/perception/BallCandidateProvider.h"
#include "eeball/perception/BallPatchProvider.h"
#include "eeball/perception/CandidatePipeline.h"
#include "eeball/perception/FieldBoundaryProvider.h"
#include "eeball/perception/FieldColorProvider.h"
#include "eeball/perception/ScanLinesProvider.h"

using namespace eeball;

namespace
{
const char* kGraph = R"(
[providers]
FieldColor = "FieldColorProvider"
ScanLines = "ScanLinesProvider"
FieldBoundary = "FieldBoundaryProvider"
BallCandidates = "BallCandidateProvider"
BallPatches = "BallPatchProvider"
)";

/// What LOADS_PARAMETERS must have registered for one field of a params struct.
struct Expected
{
  std::string value;
  bool hasRange = false;
  double lo = 0, hi = 0;
};

struct Collect
{
  std::map<std::string, Expected>& out;
  template<class T, class... Range> void operator()(const char* n, T& v, Range... range)
  {
    Expected e;
    std::ostringstream s;
    if constexpr(std::is_same_v<T, bool>)
      s << (v ? "true" : "false");
    else if constexpr(std::is_integral_v<T>)
      s << std::to_string(v);
    else
      s << v;
    e.value = s.str();
    if constexpr(sizeof...(Range) == 2)
    {
      const double r[] = {static_cast<double>(range)...};
      e.hasRange = true;
      e.lo = r[0];
      e.hi = r[1];
    }
    out[n] = e;
  }
};

template<class P> std::map<std::string, Expected> fields(P p)
{
  std::map<std::string, Expected> out;
  p.visit(Collect{out});
  return out;
}

/// The module's parameters are exactly the struct's fields, with its defaults and ranges.
void compare(const char* module, const std::map<std::string, Expected>& expected)
{
  const eeball::framework::ModuleInfo* info = eeball::framework::ModuleRegistry::instance().find(module);
  CHECK(info != nullptr);
  if(!info)
    return;
  eeball::framework::Blackboard bb;
  eeball::framework::Blackboard::Scope scope(bb);
  auto m = info->create();
  CHECK(!expected.empty());
  CHECK(info->parameters.size() == expected.size());
  for(const eeball::framework::ParameterInfo& pi : info->parameters)
  {
    auto it = expected.find(pi.name);
    if(it == expected.end())
    {
      testing_support::fail(__FILE__, __LINE__, std::string(module) + "." + pi.name + " is not a field of its struct");
      continue;
    }
    ++testing_support::checks();
    if(pi.show(*m) != it->second.value || pi.defaultText != it->second.value)
      testing_support::fail(__FILE__, __LINE__, std::string(module) + "." + pi.name + ": module default " +
                            pi.show(*m) + " (declared " + pi.defaultText + ") != struct default " + it->second.value);
    if(it->second.hasRange)
      CHECK(pi.hasRange && pi.lo == it->second.lo && pi.hi == it->second.hi);
  }
}

void defaults()
{
  compare("FieldColorProvider", fields(FieldColorParams{}));
  compare("ScanLinesProvider", fields(ScanLineParams{}));
  compare("FieldBoundaryProvider", fields(FieldBoundaryParams{}));
  compare("BallCandidateProvider", fields(BallCandidateParams{}));
  // the provider's own switch beside the extractor's struct
  auto patchFields = fields(PatchParams{});
  patchFields["lazy"] = Expected{"true"};
  compare("BallPatchProvider", patchFields);
  // the struct's range is enforced when a config sets the field
  bool rejected = false;
  try
  {
    eeball::framework::ModuleManager mm(
        "modules_test", toml::parse(std::string(kGraph) + "[parameters.BallCandidateProvider]\nmaxCandidates = 500\n"),
        {"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
  }
  catch(const std::exception& e)
  {
    rejected = std::string(e.what()).find("maxCandidates") != std::string::npos;
  }
  CHECK(rejected);
}

void sameResults()
{
  synthetic::Scene s;
  s.balls.push_back({Eigen::Vector3d(2.0, 0.2, 0.05), 0.05});
  s.balls.push_back({Eigen::Vector3d(3.0, -0.6, 0.05), 0.05});
  const CameraInfo ci = synthetic::info();
  const CameraMatrix cm = synthetic::pose(0.5, 0.12);
  const Image img = synthetic::render(s, ci, cm);

  toml::table config = toml::parse(std::string(kGraph) + "[parameters.BallCandidateProvider]\nmaxCandidates = 1\n");
  eeball::framework::ModuleManager limited("modules_test", config, {"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
  eeball::framework::ModuleManager manager("modules_test", toml::parse(kGraph),
                                   {"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
  for(eeball::framework::ModuleManager* mm : {&manager, &limited})
  {
    eeball::framework::Blackboard& bb = mm->blackboard();
    bb.get<Image>("Image") = img;
    bb.get<CameraInfo>("CameraInfo") = ci;
    bb.get<CameraMatrix>("CameraMatrix") = cm;
    mm->runFrame();
  }
  const BallCandidates& bc = manager.blackboard().get<BallCandidates>("BallCandidates");
  const BallPatches& bp = manager.blackboard().get<BallPatches>("BallPatches");
  CandidatePipeline p;
  p.run(img, ci, cm);
  CHECK(bc.candidates.size() == p.candidates.candidates.size());
  CHECK(bc.candidates.size() >= 2);
  CHECK(bp.patches.size() == bc.candidates.size());
  for(size_t i = 0; i < std::min(bc.candidates.size(), p.candidates.candidates.size()); ++i)
  {
    CHECK(bc.candidates[i].x == p.candidates.candidates[i].x && bc.candidates[i].y == p.candidates.candidates[i].y);
    CHECK(std::memcmp(bp.pixels(i).data(), p.ballPatches.patches[i].data(), 32 * 32 * 3) == 0);  // lazily cut
  }
  CHECK(limited.blackboard().get<BallCandidates>("BallCandidates").candidates.size() == 1);
  const auto order = manager.order();
  CHECK(order.size() == 5);
  if(order.size() == 5)
  {
    CHECK(order.front() == "FieldColorProvider");
    CHECK(order.back() == "BallPatchProvider" || order[3] == "BallPatchProvider");
  }
}
void configFile()
{
  // config/perception/candidates.toml (extract_candidates' graph): loads, five modules, and sets no
  // parameter (the defaults live in the params structs only)
  const std::string path = std::string(EEBALL_SOURCE_DIR) + "/config/perception/candidates.toml";
  eeball::framework::ModuleManager mm(path, {"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
  CHECK(mm.order().size() == 5);
  const toml::table file = eeball::framework::parseConfigFile(path);
  CHECK(!file.contains("parameters"));
}
}  // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"defaults", defaults},
      {"same_results", sameResults},
      {"config", configFile}};
  return testing_support::runCases(argc, argv, cases);
}
