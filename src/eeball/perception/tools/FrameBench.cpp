// frame_bench: the perception process's whole module graph per frame, in one process, on
// simulator frames. Every frame is encoded as the image_t message the camera would publish
// (YUYV, with the frame's pose) and its raw bytes go in as IncomingImage through the
// ModuleManager, as in src/eeball/processes/perception.cpp (one graph per camera). One graph
// pair per CNN level; the variants run frame by frame in rotating order, so that they share
// the machine's state. The reference: one OpenCV cvtColor(COLOR_YUV2RGB_YUYV) of a 640x480
// frame, measured in the same loop. Output: a table, or one JSON object (--json).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <emmintrin.h>
#endif

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eeball/cnn/BallNetwork.h"
#include "SimFrames.h"
#include "eeball/commandline/CommandLine.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/image/Nv12Conversion.h"
#include "eeball/image/YuyvConversion.h"
#include "eeball/perception/PatchExtractor.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPercept.h"
#include "eeball/representations/FrameTiming.h"
#include "eeball/representations/ImageStatus.h"
#include "eeball/representations/IncomingImage.h"
#include "spl/image_t.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace
{
double median(std::vector<double> v);

/// reads every cache line of [p, p + n) (the loads kept: their result feeds an empty asm)
void readThrough(const uint8_t* p, size_t n)
{
  uint8_t acc = 0;
  for(size_t i = 0; i < n; i += 64)
    acc ^= p[i];
  if(n)
    acc ^= p[n - 1];
  __asm__ volatile("" : : "r"(acc));
}

/// puts [p, p + n) out of every cache level (clflush); elsewhere reads 64 MiB of other memory
void evict(const uint8_t* p, size_t n)
{
#if defined(__x86_64__) || defined(__i386__)
  const uintptr_t first = reinterpret_cast<uintptr_t>(p) & ~uintptr_t(63);
  for(uintptr_t a = first; a < reinterpret_cast<uintptr_t>(p) + n; a += 64)
    _mm_clflush(reinterpret_cast<const void*>(a));
  _mm_mfence();
#else
  static std::vector<uint8_t> other(64u << 20, 1);
  readThrough(other.data(), other.size());
  (void)p, (void)n;
#endif
}
void prepare(bool warm, const uint8_t* p, size_t n) { warm ? readThrough(p, n) : evict(p, n); }

/// extractBox with the given kernel set against extractBoxReference (the former OpenCV path), byte
/// for byte, on random images and boxes; counts boxes, returns the boxes that differ.
long checkPatchesWith(const char* kernel, long& boxes)
{
  eeball::PatchExtractor::setKernelSet(kernel);
  long differ = 0;
  cv::RNG rng(12345);
  for(int img = 0; img < 6; ++img)
  {
    const int w = img % 2 ? 320 : 640, h = img % 2 ? 240 : 480;
    Image image;
    image.yuyv.create(h, w, CV_8UC2);
    if(img < 2)
      rng.fill(image.yuyv, cv::RNG::UNIFORM, 0, 256);  // noise: every rounding case
    else
    {
      cv::Mat bgr(h, w, CV_8UC3);
      rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
      cv::GaussianBlur(bgr, bgr, cv::Size(0, 0), 1.0 + img);
      eeball::bgrToYuyv(bgr, image.yuyv);
    }
    // the same pixels as NV12 too (Y plane, each 2 x 2 block's chroma the mean of its rows' pairs)
    eeball::Nv12Planes planes;
    eeball::yuyvToNv12(image.yuyv, planes);
    Image nv12;
    nv12.setNv12(planes.y, planes.uv);
    eeball::PatchExtractor ex;
    ex.params.fillValue = img == 3 ? 0 : (img == 4 ? 255 : 128);
    BallPatch a, b;
    for(int s = 2; s <= 300; ++s)
      for(int k = 0; k < 12; ++k)
      {
        const int x0 = rng.uniform(-s - 4, w + 4), y0 = rng.uniform(-s - 4, h + 4);
        for(const Image* layout : {&image, &nv12})
        {
          ex.extractBox(*layout, x0, y0, s, a);
          ex.extractBoxReference(*layout, x0, y0, s, b);
          ++boxes;
          if(a.rgb != b.rgb)
          {
            if(++differ <= 5)
              std::fprintf(stderr, "frame_bench: patch differs (%s kernels, %s): image %d, box (%d, %d) side %d\n",
                           kernel, layout->isNv12() ? "NV12" : "YUYV", img, x0, y0, s);
          }
        }
      }
  }
  std::printf("check-patches: kernel set %s (YUYV and NV12): %ld differ\n", kernel, differ);
  return differ;
}

/// checkPatchesWith every kernel set this machine runs, then the per-patch cost by side.
int checkPatches()
{
  long boxes = 0, differ = 0;
  for(const char* kernel : eeball::PatchExtractor::kernelSets())
    differ += checkPatchesWith(kernel, boxes);
  eeball::PatchExtractor::setKernelSet(eeball::PatchExtractor::kernelSets().back());
  Image empty;
  BallPatch a, b;
  eeball::PatchExtractor ex;
  ex.extractBox(empty, 0, 0, 20, a);
  ex.extractBoxReference(empty, 0, 0, 20, b);
  differ += a.rgb != b.rgb;
  std::printf("check-patches: %ld boxes, %ld differ\n", boxes + 1, differ);
  // per-patch cost of both paths inside the image, by box side (the candidates' sizes)
  {
    Image image;
    cv::Mat bgr(480, 640, CV_8UC3);
    cv::RNG rng(12345);
    rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
    eeball::bgrToYuyv(bgr, image.yuyv);
    eeball::PatchExtractor px;
    std::printf("  (extractBox with the %s kernel set)\n", eeball::PatchExtractor::kernelSet());
    for(const int s : {12, 24, 31, 32, 48, 64, 100, 128})
    {
      double us[2];
      std::vector<double> t[2];
      for(int k = 0; k < 800; ++k)  // alternating, in rotating order
        for(int q = 0; q < 2; ++q)
        {
          const int r = (k + q) % 2;
          const auto t0 = Clock::now();
          if(r == 0)
            px.extractBox(image, 100 + k % 200, 100, s, a);
          else
            px.extractBoxReference(image, 100 + k % 200, 100, s, b);
          t[r].push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        }
      us[0] = median(t[0]);
      us[1] = median(t[1]);
      std::printf("  side %3d: extractBox %.2f us, reference %.2f us (%.2f x)\n", s, us[0], us[1], us[0] / us[1]);
    }
  }
  return differ ? 1 : 0;
}


struct Message
{
  int camera = 0;
  std::vector<uint8_t> bytes;
};

double median(std::vector<double> v)
{
  if(v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

double percentile(std::vector<double> v, double p)
{
  if(v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx)), hi = static_cast<size_t>(std::ceil(idx));
  return v[lo] + (v[hi] - v[lo]) * (idx - lo);
}

struct CameraStats
{
  std::vector<double> frame;
  std::map<std::string, std::vector<double>> modules;
  std::vector<std::string> order;
};

/// The patch kernel set a CNN level's variant runs: the NAO's (SSSE3) beside the SSE4.2 level, the
/// scalar set beside the scalar level, the best this machine has beside AVX2.
std::string patchKernelsFor(const std::string& level)
{
  const auto sets = eeball::PatchExtractor::kernelSets();
  const std::string want = level == "sse42" ? "ssse3" : level == "scalar" ? "scalar" : sets.back();
  for(const char* k : sets)
    if(want == k)
      return want;
  return sets.back();
}

struct Variant
{
  std::string level;
  std::string patchKernels;  ///< PatchExtractor's kernel set while this variant runs
  std::unique_ptr<eeball::framework::ModuleManager> graphs[2];
  IncomingImage* incoming[2] = {nullptr, nullptr};
  const BallPercept* percept[2] = {nullptr, nullptr};
  const BallPatches* patches[2] = {nullptr, nullptr};
  const ImageStatus* status[2] = {nullptr, nullptr};
  CameraStats stats[2];
  std::string name() const { return level; }
};

}  // namespace

int main(int argc, char** argv)
{
  std::string simDir, configFile = "config/perception.pose_in_image.modules.toml", levelsArg;
  long limit = -1, passes = 1;
  bool jsonOut = false, warm = false;
  namespace cl = eeball::commandline;
  cl::CommandLine cmd("frame_bench", "Times the perception module graph per frame, image_t in, as the process runs it.",
                      "--sim DIR [--config FILE] [--levels LIST] [--limit N] [--passes N] [--cache cold|warm]\n"
                      "                   [--json] | --check-patches");
  CLI::App& app = cmd.app();
  auto* sim = app.add_option("--sim", simDir, "simulator output (eeball-simulate --out DIR): DIR/frames.jsonl, both cameras")
                  ->type_name("DIR");
  app.add_option("--config", configFile,
                 "the perception process's modules file (default config/perception.pose_in_image.modules.toml: "
                 "the pose comes with each image)")
      ->type_name("FILE");
  app.add_option("--levels", levelsArg, "CNN levels, comma separated (default: every supported level but scalar; 'all')")
      ->type_name("LIST");
  app.add_option("--limit", limit, "only the first N records of frames.jsonl")->check(cl::integerIn(0, 1000000000))->type_name("N");
  app.add_option("--passes", passes,
                 "run the frames N times (frame ids renumbered, so none is stale), the timings pooled: for "
                 "profilers, where the frame loop must outweigh reading the images (default 1)")
      ->check(cl::integerIn(1, 1000000))->type_name("N");
  std::string cache = "cold";
  app.add_option("--cache", cache,
                 "the frame's bytes before each run (and the reference conversion's input before it), outside the "
                 "timing: cold (default) flushed from every cache, as a camera's DMA buffer or a frame that waited "
                 "leaves them; warm: read once, as LCM's copy of a message it has just received leaves them")
      ->check(cl::oneOf({"cold", "warm"}))->type_name("MODE");
  std::string format = "yuyv";
  app.add_option("--format", format,
                 "pixel format of the image_t messages: yuyv (default) or nv12 (the same frames converted by "
                 "eeball::yuyvToNv12, as a Booster K1's camera delivers them); the reference stays YUYV's cvtColor")
      ->check(cl::oneOf({"yuyv", "nv12"}))->type_name("FORMAT");
  app.add_flag("--json", jsonOut, "one JSON object on stdout instead of the table");
  bool onlyCheckPatches = false;
  auto* check = app.add_flag("--check-patches", onlyCheckPatches,
                             "only compare PatchExtractor's extraction with its reference path on random YUYV and NV12 "
                             "images and boxes (every side 2..300, inside, at the borders, outside); exit 1 on a "
                             "difference");
  check->excludes(sim);
  if(const auto exit = cmd.parse(argc, argv))
    return *exit;
  if(onlyCheckPatches)
    return checkPatches();
  warm = cache == "warm";
  if(simDir.empty())
    return cmd.usageError("--sim DIR is needed (or --check-patches)");
  cv::setNumThreads(1);  // as the perception process

  try
  {
    // CNN levels: those asked for, each must be supported
    std::vector<std::string> levels;
    for(const auto lv : {eeball::cnn::Level::neon, eeball::cnn::Level::avx2, eeball::cnn::Level::sse42, eeball::cnn::Level::scalar})
    {
      const std::string name = eeball::cnn::levelName(lv);
      const bool wanted = levelsArg.empty() ? lv != eeball::cnn::Level::scalar
                                            : levelsArg == "all" || ("," + levelsArg + ",").find("," + name + ",") != std::string::npos;
      if(wanted && eeball::cnn::levelSupported(lv))
        levels.push_back(name);
      else if(wanted && !levelsArg.empty() && levelsArg != "all")
        throw std::runtime_error("level " + name + " is not supported by this build or CPU");
    }
    if(levels.empty())
      throw std::runtime_error("no CNN level to run");

    // the frames as image_t messages
    std::vector<Message> messages;
    std::vector<cv::Mat> topYuyv;  // for the reference conversion
    int64_t frameIds[2] = {0, 0};
    for(const eeball::tools::SimFrame& f : eeball::tools::readSimFrames(simDir, limit))
    {
      const cv::Mat bgr = cv::imread(f.file, cv::IMREAD_COLOR);
      if(bgr.empty())
        throw std::runtime_error("cannot read " + f.file);
      if(!f.poseOk)
        throw std::runtime_error(f.file + ": no camera pose in frames.jsonl (the benchmark sends it in image_t)");
      cv::Mat yuyv;
      eeball::bgrToYuyv(bgr, yuyv);
      spl::image_t msg{};
      const int camera = f.camera;
      msg.utime = f.utime;
      msg.frame_id = ++frameIds[camera];  // increasing per camera, as a publisher's
      msg.camera = static_cast<int8_t>(camera);
      msg.width = yuyv.cols;
      msg.height = yuyv.rows;
      msg.fx = f.fx;
      msg.fy = f.fy;
      msg.cx = f.cx;
      msg.cy = f.cy;
      std::copy(f.R, f.R + 9, msg.rotation);
      std::copy(f.t, f.t + 3, msg.translation);
      if(format == "nv12")
      {
        eeball::Nv12Planes planes;
        eeball::yuyvToNv12(yuyv, planes);
        eeball::packNv12(planes, msg.data);
        msg.row_stride = yuyv.cols;
        msg.pixel_format = spl::image_t::FORMAT_NV12;
      }
      else
      {
        msg.data.assign(yuyv.data, yuyv.data + yuyv.total() * 2);
        msg.row_stride = yuyv.cols * 2;
        msg.pixel_format = spl::image_t::FORMAT_YUYV;
      }
      msg.size = static_cast<int32_t>(msg.data.size());
      Message m;
      m.camera = camera;
      m.bytes.resize(static_cast<size_t>(msg.getEncodedSize()));
      if(msg.encode(m.bytes.data(), 0, static_cast<int>(m.bytes.size())) < 0)
        throw std::runtime_error("image_t encoding failed");
      messages.push_back(std::move(m));
      if(camera == 0 && yuyv.cols == 640 && yuyv.rows == 480 && topYuyv.size() < 8)
        topYuyv.push_back(yuyv);
    }
    if(messages.empty())
      throw std::runtime_error("no frames in " + simDir);
    if(topYuyv.empty())
      topYuyv.push_back(cv::Mat(480, 640, CV_8UC2, cv::Scalar(128, 128)));

    // one graph pair per variant, from the process's config with the level set
    const toml::table base = eeball::framework::parseConfigFile(configFile);
    std::vector<std::unique_ptr<Variant>> variants;
    for(const std::string& level : levels)
      {
        auto v = std::make_unique<Variant>();
        v->level = level;
        v->patchKernels = patchKernelsFor(level);
        toml::table config = base;
        if(!config.contains("parameters"))
          config.insert("parameters", toml::table{});
        toml::table& params = *config["parameters"].as_table();
        if(!params.contains("EarlyExitBallDetector"))
          params.insert("EarlyExitBallDetector", toml::table{});
        params["EarlyExitBallDetector"].as_table()->insert_or_assign("level", level);
        for(int c = 0; c < 2; ++c)
        {
          v->graphs[c] = std::make_unique<eeball::framework::ModuleManager>(configFile, config,
                                                                           std::set<std::string>{"IncomingImage", "RobotStates"});
          eeball::framework::Blackboard& bb = v->graphs[c]->blackboard();
          v->incoming[c] = &bb.get<IncomingImage>("IncomingImage");
          v->status[c] = &bb.get<ImageStatus>("ImageStatus");
          if(v->graphs[c]->hasProvider("BallPercept"))
            v->percept[c] = &bb.get<BallPercept>("BallPercept");
          if(v->graphs[c]->hasProvider("BallPatches"))
            v->patches[c] = &bb.get<BallPatches>("BallPatches");
        }
        variants.push_back(std::move(v));
      }

    // frame by frame: every variant (rotating order), then the reference conversion
    std::vector<double> reference;
    cv::Mat rgb;
    long rejected = 0, seen[2] = {0, 0}, processed[2] = {0, 0};
    if(passes < 1)
      throw std::runtime_error("--passes must be at least 1");
    for(size_t step = 0; step < static_cast<size_t>(passes) * messages.size(); ++step)
    {
      const size_t f = step % messages.size();
      const size_t pass = step / messages.size();
      Message& m = messages[f];
      if(pass > 0 && f == 0)  // the next pass continues each camera's frame ids (outside the timing)
        for(Message& r : messages)
        {
          spl::image_t msg;
          if(msg.decode(r.bytes.data(), 0, static_cast<int>(r.bytes.size())) < 0)
            throw std::runtime_error("image_t decoding failed");
          msg.frame_id = ++frameIds[r.camera];
          if(msg.encode(r.bytes.data(), 0, static_cast<int>(r.bytes.size())) < 0)
            throw std::runtime_error("image_t encoding failed");
        }
      for(size_t k = 0; k < variants.size(); ++k)
      {
        Variant& v = *variants[(f + k) % variants.size()];
        *v.incoming[m.camera] = IncomingImage{m.bytes.data(), m.bytes.size(),
                                              m.camera ? CameraId::bottom : CameraId::top, 0};
        eeball::PatchExtractor::setKernelSet(v.patchKernels.c_str());
        prepare(warm, m.bytes.data(), m.bytes.size());
        const auto t0 = Clock::now();
        v.graphs[m.camera]->runFrame();
        const auto t1 = Clock::now();
        if(!v.status[m.camera]->accepted)
        {
          ++rejected;
          continue;
        }
        CameraStats& s = v.stats[m.camera];
        s.frame.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
        const FrameTiming& timing = v.graphs[m.camera]->timing();
        if(s.order.empty())
          s.order = timing.moduleNames;
        for(size_t i = 0; i < timing.moduleNames.size(); ++i)
          s.modules[timing.moduleNames[i]].push_back(timing.moduleMicros[i]);
      }
      if(pass == 0 && variants[0]->percept[m.camera] && variants[0]->status[m.camera]->accepted)
      {
        ++processed[m.camera];
        seen[m.camera] += variants[0]->percept[m.camera]->seen ? 1 : 0;
      }
      if(m.camera == 0)
      {
        const cv::Mat& src = topYuyv[f % topYuyv.size()];
        prepare(warm, src.data, src.total() * src.elemSize());
        const auto t0 = Clock::now();
        cv::cvtColor(src, rgb, cv::COLOR_YUV2RGB_YUYV);
        const auto t1 = Clock::now();
        reference.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
    }

    json out = {{"reference_us_median", median(reference)},
                {"reference", "cv::cvtColor(COLOR_YUV2RGB_YUYV), 640x480, one call, same process"},
                {"messages", messages.size()},
                {"passes", passes},
                {"cache", warm ? "warm" : "cold"},
                {"frames_top", processed[0]},
                {"frames_bottom", processed[1]},
                {"balls_seen_top", seen[0]},
                {"balls_seen_bottom", seen[1]},
                {"rejected", rejected},
                {"config", configFile},
                {"format", format}};
    json lv = json::object();
    for(const auto& v : variants)
    {
      json cams = json::object();
      for(int c = 0; c < 2; ++c)
      {
        const CameraStats& s = v->stats[c];
        json mods = json::object();
        for(const std::string& name : s.order)
          mods[name] = median(s.modules.at(name));
        cams[c ? "bottom" : "top"] = {{"frames", s.frame.size()},
                                      {"frame_us_median", median(s.frame)},
                                      {"frame_us_p99", percentile(s.frame, 0.99)},
                                      {"modules_us_median", mods},
                                      {"module_order", s.order}};
      }
      cams["patch_kernels"] = v->patchKernels;
      lv[v->level] = cams;
    }
    out["levels"] = lv;

    if(jsonOut)
    {
      std::cout << out.dump(2) << "\n";
      return 0;
    }
    std::printf("frames: %zu messages (%ld top, %ld bottom processed), reference cvtColor(YUYV->RGB) 640x480: %.1f us median\n",
                messages.size(), processed[0], processed[1], median(reference));
    for(const auto& v : variants)
      for(int c = 0; c < 2; ++c)
      {
        const CameraStats& s = v->stats[c];
        const double fm = median(s.frame);
        std::printf("%-28s %-6s frame median %8.1f us (%.2f x ref)  p99 %8.1f us |", (v->name() + " (" + v->patchKernels + ")").c_str(),
                    c ? "bottom" : "top", fm, fm / std::max(1e-9, median(reference)), percentile(s.frame, 0.99));
        for(const std::string& name : s.order)
          std::printf(" %s %.1f", name.c_str(), median(s.modules.at(name)));
        std::printf("\n");
      }
    return 0;
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "frame_bench: %s\n", e.what());
    return 2;
  }
}
