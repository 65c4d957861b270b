// The framework modules: registered, parameter defaults equal to the plain
// classes' defaults, a config overrides them, and a frame through the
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

struct ValueText
{
  std::map<std::string, std::string>& out;
  template<class T, class... Range> void operator()(const char* n, T& v, Range...)
  {
    std::ostringstream s;
    if constexpr(std::is_same_v<T, bool>)
      s << (v ? "true" : "false");
    else if constexpr(std::is_integral_v<T>)
      s << std::to_string(v);
    else
      s << v;
    out[n] = s.str();
  }
};

/// name -> value text of a params struct, formatted like ParameterInfo::show
template<class P> std::map<std::string, std::string> values(P p)
{
  std::map<std::string, std::string> out;
  p.visit(ValueText{out});
  return out;
}

void compare(const char* module, const std::map<std::string, std::string>& expected)
{
  const eeball::framework::ModuleInfo* info = eeball::framework::ModuleRegistry::instance().find(module);
  CHECK(info != nullptr);
  if(!info)
    return;
  eeball::framework::Blackboard bb;
  eeball::framework::Blackboard::Scope scope(bb);
  auto m = info->create();
  CHECK(info->parameters.size() == expected.size());
  for(const eeball::framework::ParameterInfo& pi : info->parameters)
  {
    auto it = expected.find(pi.name);
    if(it == expected.end())
    {
      testing_support::fail(__FILE__, __LINE__, std::string(module) + "." + pi.name + " missing in the plain params");
      continue;
    }
    ++testing_support::checks();
    if(pi.show(*m) != it->second)
      testing_support::fail(__FILE__, __LINE__, std::string(module) + "." + pi.name + ": module default " +
                            pi.show(*m) + " != class default " + it->second);
  }
}

void defaults()
{
  compare("FieldColorProvider", values(FieldColorParams{}));
  compare("ScanLinesProvider", values(ScanLineParams{}));
  compare("FieldBoundaryProvider", values(FieldBoundaryParams{}));
  compare("BallCandidateProvider", values(BallCandidateParams{}));
  compare("BallPatchProvider", values(PatchParams{}));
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
    CHECK(std::memcmp(bp.patches[i].data(), p.ballPatches.patches[i].data(), 32 * 32 * 3) == 0);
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
  // config/perception/candidates.toml: loads, and holds exactly the code defaults
  const std::string path = std::string(EEBALL_SOURCE_DIR) + "/config/perception/candidates.toml";
  eeball::framework::ModuleManager mm(path, {"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
  CHECK(mm.order().size() == 5);
  const toml::table file = eeball::framework::parseConfigFile(path);
  const toml::table* params = file["parameters"].as_table();
  CHECK(params != nullptr);
  const std::map<std::string, std::map<std::string, std::string>> expected = {
    {"FieldColorProvider", values(FieldColorParams{})},
    {"ScanLinesProvider", values(ScanLineParams{})},
    {"FieldBoundaryProvider", values(FieldBoundaryParams{})},
    {"BallCandidateProvider", values(BallCandidateParams{})},
    {"BallPatchProvider", values(PatchParams{})}};
  for(const auto& [module, defaults] : expected)
  {
    const toml::table* own = params ? (*params)[module].as_table() : nullptr;
    CHECK(own != nullptr);
    if(!own)
      continue;
    CHECK(own->size() == defaults.size());
    for(const auto& [name, text] : defaults)
    {
      const toml::node* node = own->get(name);
      ++testing_support::checks();
      if(!node)
      {
        testing_support::fail(__FILE__, __LINE__, module + "." + name + " missing in " + path);
        continue;
      }
      std::ostringstream v;
      if(auto b = node->value_exact<bool>())
        v << (*b ? "true" : "false");
      else if(auto i = node->value_exact<int64_t>())
        v << *i;
      else if(auto d = node->value_exact<double>())
        v << static_cast<float>(*d);
      if(v.str() != text)
        testing_support::fail(__FILE__, __LINE__, module + "." + name + ": " + path + " has " + v.str() +
                              ", the code default is " + text);
    }
  }
}
}  // namespace

int main(int argc, char** argv)
{
  const char* which = argc > 1 ? argv[1] : "all";
  auto want = [&](const char* n) { return !std::strcmp(which, "all") || !std::strcmp(which, n); };
  if(want("defaults"))
    defaults();
  if(want("same_results"))
    sameResults();
  if(want("config"))
    configFile();
  return testing_support::finish("perception modules_test");
}
