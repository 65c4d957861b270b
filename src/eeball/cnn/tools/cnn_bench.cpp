// Times the engine, one thread, one patch per call, steady clock per call; prints one JSON object.
//   cnn_bench [--stage1 F] [--stage2 F] [--vectors F] [--measurements N] [--levels scalar,sse42,avx2,neon]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "eeball/cnn/BallNetwork.h"
#include "eeball/commandline/CommandLine.h"
#include "eeball/cnn/TestVectors.h"
#include "eeball/framework/DataPaths.h"

namespace
{
using Clock = std::chrono::steady_clock;

struct Stats
{
  double median, mean, std, min, max;
};

Stats stats(std::vector<double> v)
{
  Stats s{};
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.min = v.front();
  s.max = v.back();
  double sum = 0, sq = 0;
  for(double x : v)
    sum += x;
  s.mean = sum / v.size();
  for(double x : v)
    sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / v.size());
  return s;
}

template <class F>
Stats timeCalls(int n, int patches, F&& f)
{
  for(int i = 0; i < 2000; ++i) // warm-up
    f(i % patches);
  std::vector<double> t(n);
  for(int i = 0; i < n; ++i)
  {
    const auto a = Clock::now();
    f(i % patches);
    const auto b = Clock::now();
    t[i] = std::chrono::duration<double, std::micro>(b - a).count();
  }
  return stats(t);
}

void print(const char* name, const Stats& s, bool comma)
{
  std::printf("\"%s\": {\"median\": %.4f, \"mean\": %.4f, \"std\": %.4f, \"min\": %.4f, \"max\": %.4f}%s", name,
              s.median, s.mean, s.std, s.min, s.max, comma ? ", " : "");
}
volatile float sink;
} // namespace

int main(int argc, char** argv)
{
  // defaults from the data root (src/eeball/framework/DataPaths.h), not the current directory
  std::string s1 = "config/models/ball_stage1.eenn", s2 = "config/models/ball_stage2.eenn",
              tv = "config/models/test_vectors.bin", levels = "all";
  int n = 3600;
  namespace cl = eeball::commandline;
  cl::CommandLine cmd("cnn_bench",
                      "Times the engine on one thread, one patch per call, on the test vectors' patches, for each\n"
                      "level (default all compiled and supported); prints one JSON object. Defaults: the shipped\n"
                      "networks under <data root>/config/models (EEBALL_DATA_DIR, <prefix>/share/eeball or the source tree).",
                      "[--stage1 F] [--stage2 F] [--vectors F] [--measurements N] [--levels L,...]");
  CLI::App& app = cmd.app();
  app.add_option("--stage1", s1, "stage 1 model (default config/models/ball_stage1.eenn)")->type_name("F");
  app.add_option("--stage2", s2, "stage 2 model (default config/models/ball_stage2.eenn)")->type_name("F");
  app.add_option("--vectors", tv, "test vectors (default config/models/test_vectors.bin)")->type_name("F");
  app.add_option("--measurements", n, "timed calls per level and stage (default 3600)")
      ->check(cl::integerIn(1, 100000000))->type_name("N");
  app.add_option("--levels", levels, "comma-separated levels, or all (default)")->type_name("L,...");
  if(const auto exit = cmd.parse(argc, argv))
    return *exit;
  try
  {
    s1 = eeball::framework::dataPath(s1);
    s2 = eeball::framework::dataPath(s2);
    tv = eeball::framework::dataPath(tv);
    const auto base = eeball::cnn::BallNetwork::load(s1, s2);
    const auto vec = eeball::cnn::TestVectors::read(tv);
    const int np = vec.count;
    // timer overhead
    std::vector<double> ov(n);
    for(int i = 0; i < n; ++i)
    {
      const auto a = Clock::now();
      const auto b = Clock::now();
      ov[i] = std::chrono::duration<double, std::micro>(b - a).count();
    }
    std::printf("{\"measurements\": %d, \"patches\": %d, \"timer_overhead_us_median\": %.4f, \"best\": \"%s\", \"levels\": {",
                n, np, stats(ov).median, eeball::cnn::levelName(eeball::cnn::bestAvailableLevel()));
    bool first = true;
    for(eeball::cnn::Level l : eeball::cnn::kLevels)
    {
      if(!eeball::cnn::levelSupported(l) || (levels != "all" && levels.find(eeball::cnn::levelName(l)) == std::string::npos))
        continue;
      const auto net = base.withLevel(l);
      eeball::cnn::Scratch scratch;
      const Stats full = timeCalls(n, np, [&](int i) { sink = net.full(vec.patch(i), scratch).x; });
      const Stats st1 = timeCalls(n, np, [&](int i) { sink = net.stage1(vec.patch(i), scratch); });
      // stage 2 on the features of each patch: stage1 outside the timed region
      std::vector<double> t2(n);
      for(int i = 0; i < n + 2000; ++i)
      {
        net.stage1(vec.patch(i % np), scratch);
        const auto a = Clock::now();
        sink = net.stage2(scratch).x;
        const auto b = Clock::now();
        if(i >= 2000)
          t2[i - 2000] = std::chrono::duration<double, std::micro>(b - a).count();
      }
      const Stats st2 = stats(t2);
      int exits = 0;
      for(int i = 0; i < np; ++i)
        exits += net.exitRejects(net.stage1(vec.patch(i), scratch));
      eeball::cnn::Result r;
      const Stats ee = timeCalls(n, np, [&](int i) { sink = float(net.detect(vec.patch(i), scratch, r)); });
      const Stats eeFull = timeCalls(n, np, [&](int i) {
        sink = net.stage1(vec.patch(i), scratch);
        sink = net.stage2(scratch).x;
      });
      // mean per patch over the patch distribution: every patch timed in 7 rounds (per call), its
      // median taken (robust to preemption on a shared machine), then the mean over the patches
      auto passes = [&](auto&& fn) {
        constexpr int rounds = 7;
        std::vector<double> t(std::size_t(np) * rounds), per(np);
        for(int rep = 0; rep < rounds; ++rep)
          for(int i = 0; i < np; ++i)
          {
            const auto a = Clock::now();
            fn(i);
            const auto b = Clock::now();
            t[std::size_t(i) * rounds + rep] = std::chrono::duration<double, std::micro>(b - a).count();
          }
        for(int i = 0; i < np; ++i)
        {
          std::sort(t.begin() + std::ptrdiff_t(i) * rounds, t.begin() + std::ptrdiff_t(i + 1) * rounds);
          per[i] = t[std::size_t(i) * rounds + rounds / 2];
        }
        Stats s = stats(per);
        s.median = s.mean; // the figure reported is the mean over patches
        return s;
      };
      const Stats eePass = passes([&](int i) { sink = float(net.detect(vec.patch(i), scratch, r)); });
      const Stats fullPass = passes([&](int i) { sink = net.full(vec.patch(i), scratch).x; });
      std::printf("%s\"%s\": {", first ? "" : ", ", eeball::cnn::levelName(l));
      print("ee_pass_mean", eePass, true);
      print("full_pass_mean", fullPass, true);
      print("full", full, true);
      print("stage1", st1, true);
      print("stage2", st2, true);
      print("ee_full", eeFull, true);
      print("ee_pipeline", ee, true);
      std::printf("\"exit_rate\": %.5f}", double(exits) / np);
      first = false;
    }
    std::printf("}}\n");
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "cnn_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
