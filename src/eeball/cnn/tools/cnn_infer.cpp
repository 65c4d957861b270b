// cnn_infer: batch inference of the C++ ball engine (src/eeball/cnn) for eeball-evaluate.
//
//   cnn_infer STAGE1.eenn STAGE2.eenn PATCHES.u8 OUT.f32 [--level LEVEL] [--repeat K]
//
// PATCHES.u8: N x 32 x 32 x 3 uint8 RGB. OUT.f32: N x 4 float32 rows
// [exit confidence, stage-2 confidence, x, y] (stage 2 is run on every patch, so both of the
// paper's tables can be computed). Prints one JSON line: n, level, thresholds and the mean
// microseconds per patch of stage1, stage2 and full (the median of K passes).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "eeball/cnn/BallNetwork.h"
#include "eeball/commandline/CommandLine.h"

int main(int argc, char** argv)
{
  std::string stage1, stage2, patchesFile, outFile, levelName;
  int repeat = 1;
  eeball::commandline::CommandLine cl(
      "cnn_infer",
      "Batch inference of the C++ ball engine. PATCHES.u8: N x 32 x 32 x 3 uint8 RGB; OUT.f32: N rows of\n"
      "[exit confidence, stage-2 confidence, x, y]. Prints one JSON line: n, level, thresholds, mean us per\n"
      "patch of stage1, stage2, full (median of K passes).",
      "STAGE1.eenn STAGE2.eenn PATCHES.u8 OUT.f32 [--level LEVEL] [--repeat K]");
  CLI::App& app = cl.app();
  app.add_option("stage1", stage1, "stage 1 model (.eenn)")->required()->type_name("STAGE1.eenn");
  app.add_option("stage2", stage2, "stage 2 model (.eenn)")->required()->type_name("STAGE2.eenn");
  app.add_option("patches", patchesFile, "N x 32 x 32 x 3 uint8 RGB patches")->required()->type_name("PATCHES.u8");
  app.add_option("out", outFile, "N x 4 float32 results")->required()->type_name("OUT.f32");
  app.add_option("--level", levelName, "SIMD level (default: the best this CPU runs)")
      ->check(eeball::commandline::satisfies(
          [](const std::string& v) {
            eeball::cnn::Level l;
            return eeball::cnn::levelFromName(v, l);
          },
          "a CNN level (scalar, sse42, avx2, neon)"));
  app.add_option("--repeat", repeat, "timed passes (the median is printed)")->check(eeball::commandline::integerIn(1, 100000));
  if(const auto exit = cl.parse(argc, argv))
    return *exit;
  eeball::cnn::Level level = eeball::cnn::bestAvailableLevel();
  if(!levelName.empty())
    eeball::cnn::levelFromName(levelName, level);
  try
  {
    eeball::cnn::BallNetwork net = eeball::cnn::BallNetwork::load(stage1, stage2, level);
    std::ifstream in(patchesFile, std::ios::binary);
    std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t side = 32 * 32 * 3;
    if(data.size() % side != 0)
      throw std::runtime_error("patch file size is not a multiple of 3072");
    const size_t n = data.size() / side;
    std::vector<float> out(n * 4);
    eeball::cnn::Scratch scratch;
    using clk = std::chrono::steady_clock;
    std::vector<double> pass1, pass2, passFull;  // per pass: mean us per patch
    volatile float sink = 0.f;
    for(int k = 0; k < repeat; ++k)
    {
      double t1 = 0, t2 = 0;
      for(size_t i = 0; i < n; ++i)
      {
        auto a = clk::now();
        const float e = net.stage1(&data[i * side], scratch);
        auto b = clk::now();
        const eeball::cnn::Result r = net.stage2(scratch);
        auto c = clk::now();
        t1 += std::chrono::duration<double, std::micro>(b - a).count();
        t2 += std::chrono::duration<double, std::micro>(c - b).count();
        out[i * 4 + 0] = e;
        out[i * 4 + 1] = r.confidence;
        out[i * 4 + 2] = r.x;
        out[i * 4 + 3] = r.y;
      }
      auto a = clk::now();
      for(size_t i = 0; i < n; ++i)
        sink = sink + net.full(&data[i * side], scratch).confidence;
      const double tf = std::chrono::duration<double, std::micro>(clk::now() - a).count();
      if(n)
      {
        pass1.push_back(t1 / n);
        pass2.push_back(t2 / n);
        passFull.push_back(tf / n);
      }
    }
    // the median pass (lower middle for an even count), never the fastest
    auto median = [](std::vector<double> v) {
      if(v.empty())
        return 0.0;
      std::sort(v.begin(), v.end());
      return v[(v.size() - 1) / 2];
    };
    std::ofstream o(outFile, std::ios::binary);
    o.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size() * sizeof(float)));
    if(!o)
      throw std::runtime_error("cannot write output");
    std::printf("{\"n\": %zu, \"level\": \"%s\", \"exit_threshold\": %.9g, \"accept_threshold\": %.9g, "
                "\"stage1_us\": %.4f, \"stage2_us\": %.4f, \"full_us\": %.4f, \"repeat\": %d}\n",
                n, eeball::cnn::levelName(net.level()), net.exitThreshold(), net.acceptThreshold(), median(pass1),
                median(pass2), median(passFull), repeat);
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "cnn_infer: %s\n", e.what());
    return 1;
  }
  return 0;
}
