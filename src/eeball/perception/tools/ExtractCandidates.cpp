// extract_candidates: runs the perception process's candidate modules
// (FieldColorProvider, ScanLinesProvider, FieldBoundaryProvider,
// BallCandidateProvider, BallPatchProvider) through the framework's
// ModuleManager on frames read from files, and writes the candidates and
// their 32x32 RGB patches. Input: a simulator folder (frames.jsonl) or a
// COCO-style annotation file whose image entries carry the camera pose.
// Output format: docs/candidates.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "SimFrames.h"
#include "eeball/commandline/CommandLine.h"
#include "eeball/image/Nv12Conversion.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/image/YuyvConversion.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/FieldBoundary.h"
#include "eeball/representations/FieldColor.h"
#include "eeball/representations/FrameTiming.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ScanLines.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
const char* kModules[][2] = {{"FieldColor", "FieldColorProvider"},
                             {"ScanLines", "ScanLinesProvider"},
                             {"FieldBoundary", "FieldBoundaryProvider"},
                             {"BallCandidates", "BallCandidateProvider"},
                             {"BallPatches", "BallPatchProvider"}};

using eeball::tools::SimFrame;
using Frame = SimFrame;
double num(const json& j, const char* key, double def = NAN) { return eeball::tools::jsonNumber(j, key, def); }

std::vector<Frame> readCoco(const fs::path& file, const fs::path& imageDir)
{
  std::ifstream in(file);
  if(!in)
    throw std::runtime_error("cannot read " + file.string());
  json j = json::parse(in);
  std::map<int64_t, json> balls;
  std::set<int64_t> ballCategories;
  for(const json& c : j.value("categories", json::array()))
    if(c.value("name", "") == "ball" || c.value("name", "") == "sports ball")
      ballCategories.insert(c.value("id", -1));
  for(const json& a : j.value("annotations", json::array()))
  {
    if(!ballCategories.empty() && !ballCategories.count(a.value("category_id", -1)))
      continue;
    const int64_t id = a.value("image_id", -1);
    if(!balls.count(id))
      balls[id] = json::array();
    balls[id].push_back(a);
  }
  std::vector<Frame> frames;
  for(const json& im : j.value("images", json::array()))
  {
    Frame f;
    f.file = (imageDir / im.value("file_name", "")).string();
    f.frameId = im.value("id", static_cast<int64_t>(-1));
    f.utime = static_cast<int64_t>(num(im, "utime", 0));
    eeball::tools::readPose(im.contains("camera_pose") ? im["camera_pose"] : im, f);
    json gt = {{"annotations", balls.count(f.frameId) ? balls[f.frameId] : json::array()}};
    f.groundTruth = gt;
    frames.push_back(std::move(f));
  }
  return frames;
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
}  // namespace

int main(int argc, char** argv)
{
  std::string simDir, cocoFile, imageDir, outDir, configFile, debugDir, only;
  long limit = -1;
  int repeat = 1;
  bool writePatches = true, jsonOut = false, quiet = false;
  namespace cl = eeball::commandline;
  cl::CommandLine cmd("extract_candidates",
                      "Runs the perception process's candidate modules on frames read from files and writes the\n"
                      "candidates and their 32x32 RGB patches (docs/candidates.md).",
                      "(--sim DIR | --coco ANNOTATIONS.json [--images DIR]) [--out DIR]\n"
                      "                          [--config FILE] [--limit N] [--repeat K] [--no-patches] [--json] [--quiet]");
  CLI::App& app = cmd.app();
  auto* sim = app.add_option("--sim", simDir, "simulator output: DIR/frames.jsonl, images relative to DIR")->type_name("DIR");
  auto* coco = app.add_option("--coco", cocoFile,
                              "COCO-style annotations; every image entry needs fx, fy, cx, cy, rotation[9], "
                              "translation[3] (and optionally camera 0/1)")
                   ->type_name("FILE");
  sim->excludes(coco);
  app.add_option("--images", imageDir, "--coco: the images' folder (default: the annotation file's folder)")
      ->type_name("DIR")->needs(coco);
  app.add_option("--out", outDir, "write DIR/candidates.jsonl, DIR/patches.u8 (N x 32 x 32 x 3 RGB), DIR/summary.json")
      ->type_name("DIR");
  app.add_option("--config", configFile, "take [parameters.<Module>] of the candidate modules from this TOML file")
      ->type_name("FILE");
  app.add_option("--limit", limit, "only the first N frames")->check(cl::integerIn(0, 1000000000))->type_name("N");
  app.add_option("--repeat", repeat, "run every frame K times, report each module's median run (timing only)")
      ->check(cl::integerIn(1, 100000))->type_name("K");
  bool noPatches = false;
  app.add_flag("--no-patches", noPatches, "do not write patches.u8 (patches are still extracted and timed)");
  app.add_flag("--json", jsonOut, "one JSON summary on stdout");
  app.add_flag("--quiet", quiet, "no progress lines");
  app.add_option("--debug", debugDir,
                 "also write DIR/<image>_debug.png: scan-line colour classes, field boundary, candidates")
      ->type_name("DIR");
  app.add_option("--only", only, "only frames whose file name contains TEXT")->type_name("TEXT");
  if(const auto exit = cmd.parse(argc, argv))
    return *exit;
  writePatches = !noPatches;
  if(simDir.empty() == cocoFile.empty())
    return cmd.usageError("give exactly one of --sim and --coco");

  // one thread, as on the robot (one core per camera process): OpenCV's thread pool costs more
  // than it saves on 32x32 patches
  cv::setNumThreads(1);
  try
  {
    std::vector<Frame> frames = !simDir.empty()
      ? eeball::tools::readSimFrames(simDir)
      : readCoco(cocoFile, imageDir.empty() ? fs::path(cocoFile).parent_path() : fs::path(imageDir));
    if(!only.empty())
      frames.erase(std::remove_if(frames.begin(), frames.end(),
                                  [&](const Frame& f) { return f.file.find(only) == std::string::npos; }),
                   frames.end());
    if(limit >= 0 && static_cast<long>(frames.size()) > limit)
      frames.resize(static_cast<size_t>(limit));

    // the module graph: our five modules, parameters from --config
    toml::table config;
    toml::table providers;
    for(auto& m : kModules)
      providers.insert(m[0], m[1]);
    config.insert("providers", providers);
    std::string configName = "extract_candidates (built-in graph)";
    toml::table params;
    if(!configFile.empty())
    {
      toml::table file = eeball::framework::parseConfigFile(configFile);
      if(const toml::table* p = file["parameters"].as_table())
        for(auto& m : kModules)
          if(const toml::table* own = (*p)[m[1]].as_table())
            params.insert(m[1], *own);
      configName = configFile;
    }
    // every patch is written (and timed with the patch module): cut them all there, not lazily
    toml::table* patchParams = params.get_as<toml::table>("BallPatchProvider");
    if(!patchParams)
      patchParams = params.insert("BallPatchProvider", toml::table{}).first->second.as_table();
    patchParams->insert_or_assign("lazy", false);
    config.insert("parameters", params);
    eeball::framework::ModuleManager manager(configName, config, {"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
    eeball::framework::Blackboard& bb = manager.blackboard();
    Image& image = bb.get<Image>("Image");
    CameraInfo& info = bb.get<CameraInfo>("CameraInfo");
    CameraMatrix& matrix = bb.get<CameraMatrix>("CameraMatrix");
    bb.get<BallPrediction>("BallPrediction").valid = false;
    const BallCandidates& candidates = bb.get<BallCandidates>("BallCandidates");
    const BallPatches& patches = bb.get<BallPatches>("BallPatches");  // pixels via pixels(i)
    const FieldColor& fieldColor = bb.get<FieldColor>("FieldColor");
    const FieldBoundary& boundary = bb.get<FieldBoundary>("FieldBoundary");
    const FrameTiming& timing = manager.timing();

    std::ofstream jsonl, patchFile;
    if(!outDir.empty())
    {
      fs::create_directories(outDir);
      jsonl.open(fs::path(outDir) / "candidates.jsonl");
      if(writePatches)
        patchFile.open(fs::path(outDir) / "patches.u8", std::ios::binary);
      if(!jsonl || (writePatches && !patchFile))
        throw std::runtime_error("cannot write to " + outDir);
    }

    std::vector<double> stageTop, stageBottom, totalTop, totalBottom, counts;
    int64_t patchCount = 0;
    long skipped = 0, processed = 0;
    int maxCount = 0;
    cv::Mat bgr;
    for(size_t fi = 0; fi < frames.size(); ++fi)
    {
      const Frame& f = frames[fi];
      std::string why;
      if(!eeball::tools::loadFrame(f, bgr, image, info, matrix, why))  // (an NV12 file: its bytes, not BGR)
      {
        std::cerr << "extract_candidates: skipping " << f.file << " (" << why << ")\n";
        ++skipped;
        continue;
      }

      // --repeat K: every module's median run of the K (the lower middle one for an even K), never the fastest
      std::vector<std::vector<double>> runs(timing.moduleMicros.size());
      for(int k = 0; k < repeat; ++k)
      {
        manager.runFrame();
        for(size_t m = 0; m < runs.size(); ++m)
          runs[m].push_back(timing.moduleMicros[m]);
      }
      std::vector<double> best(runs.size());
      for(size_t m = 0; m < runs.size(); ++m)
      {
        std::sort(runs[m].begin(), runs[m].end());
        best[m] = runs[m][(runs[m].size() - 1) / 2];
      }
      ++processed;
      double stage = 0, patchUs = 0;
      json tj = json::object();
      for(size_t m = 0; m < best.size(); ++m)
      {
        tj[timing.moduleNames[m]] = best[m];
        if(timing.moduleNames[m] == "BallPatchProvider")
          patchUs += best[m];
        else
          stage += best[m];
      }
      tj["candidates"] = stage;
      tj["patches"] = patchUs;
      tj["total"] = stage + patchUs;
      (f.camera == 1 ? stageBottom : stageTop).push_back(stage);
      (f.camera == 1 ? totalBottom : totalTop).push_back(stage + patchUs);
      const int n = static_cast<int>(candidates.candidates.size());
      counts.push_back(n);
      maxCount = std::max(maxCount, n);

      if(jsonl.is_open())
      {
        json cj = json::array();
        for(int i = 0; i < n; ++i)
        {
          const BallCandidate& c = candidates.candidates[i];
          const BallPatch& p = patches.patches[i];
          cj.push_back({{"x", c.x}, {"y", c.y}, {"radius", c.radius}, {"score", c.score},
                        {"source", sourceName(c.source)}, {"box", {p.originX, p.originY, p.size}},
                        {"patch", writePatches ? patchCount + i : -1}});
        }
        json line = {{"index", fi}, {"file", f.file}, {"frame_id", f.frameId}, {"utime", f.utime},
                     {"camera", f.camera}, {"width", image.width()}, {"height", image.height()},
                     {"pose_valid", info.valid && matrix.valid},
                     {"field_color", {{"valid", fieldColor.valid}, {"y", fieldColor.y}, {"u", fieldColor.u},
                                      {"v", fieldColor.v}, {"support", fieldColor.support}}},
                     {"field_boundary_valid", boundary.valid},
                     {"raw_count", candidates.rawCount},
                     {"timing_us", tj},
                     {"patch_offset", writePatches ? patchCount : -1},
                     {"candidates", cj},
                     {"ground_truth", f.groundTruth}};
        jsonl << line.dump() << "\n";
        if(writePatches)
          for(int i = 0; i < n; ++i)
            patchFile.write(reinterpret_cast<const char*>(patches.pixels(i).data()), BallPatch::side * BallPatch::side * 3);
      }
      if(writePatches)
        patchCount += n;
      if(!debugDir.empty())
      {
        fs::create_directories(debugDir);
        cv::Mat dbg;
        if(image.isNv12())
        {
          eeball::nv12ToRgb({image.nv12Y, image.nv12UV}, dbg);
          cv::cvtColor(dbg, dbg, cv::COLOR_RGB2BGR);
        }
        else
          dbg = bgr.clone();
        const ScanLines& lines = bb.get<ScanLines>("ScanLines");
        const cv::Vec3b colours[4] = {{0, 120, 0}, {255, 255, 255}, {0, 0, 0}, {255, 0, 255}};
        for(const ScanLines::Line& l : lines.lines)
          for(uint32_t k = 0; k < l.segmentCount; ++k)
          {
            const ScanLines::Segment& sg = lines.segments[l.firstSegment + k];
            for(int y = sg.yStart; y < sg.yEnd && y < dbg.rows; ++y)
              dbg.at<cv::Vec3b>(y, l.x) = colours[static_cast<int>(sg.color) & 3];
          }
        for(size_t k = 1; k < boundary.points.size(); ++k)
          cv::line(dbg, cv::Point(cvRound(boundary.points[k - 1].x), cvRound(boundary.points[k - 1].y)),
                   cv::Point(cvRound(boundary.points[k].x), cvRound(boundary.points[k].y)), cv::Scalar(0, 255, 255), 1);
        for(int i = 0; i < n; ++i)
        {
          const BallPatch& p = patches.patches[i];
          cv::rectangle(dbg, cv::Rect(cvRound(p.originX), cvRound(p.originY), cvRound(p.size), cvRound(p.size)),
                        candidates.candidates[i].source == BallCandidate::Source::prediction ? cv::Scalar(255, 0, 0)
                                                                                             : cv::Scalar(0, 0, 255), 1);
        }
        if(f.groundTruth.is_object() && f.groundTruth.value("ball_visible", false) && f.groundTruth.contains("center"))
        {
          const double gu = f.groundTruth["center"][0].get<double>(), gv = f.groundTruth["center"][1].get<double>();
          const double gr = f.groundTruth.value("radius", 3.0);
          cv::circle(dbg, cv::Point(cvRound(gu), cvRound(gv)), std::max(1, cvRound(gr)), cv::Scalar(255, 255, 0), 1);
        }
        cv::imwrite((fs::path(debugDir) / (fs::path(f.file).stem().string() + "_debug.png")).string(), dbg);
      }
    }

    auto mean = [](const std::vector<double>& v) {
      return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    };
    const double m = mean(counts);
    double var = 0;
    for(double c : counts)
      var += (c - m) * (c - m);
    const double sd = counts.empty() ? 0.0 : std::sqrt(var / counts.size());
    json summary = {{"frames", processed}, {"skipped", skipped}, {"candidates", std::accumulate(counts.begin(), counts.end(), 0.0)},
                    {"patches_written", writePatches && !outDir.empty() ? patchCount : 0},
                    {"candidates_per_frame_mean", m}, {"candidates_per_frame_std", sd},
                    {"candidates_per_frame_max", maxCount},
                    {"frame_ms_median_top", percentile(stageTop, 0.5) / 1000.0},
                    {"frame_ms_p99_top", percentile(stageTop, 0.99) / 1000.0},
                    {"frame_ms_median_bottom", percentile(stageBottom, 0.5) / 1000.0},
                    {"frame_ms_p99_bottom", percentile(stageBottom, 0.99) / 1000.0},
                    {"with_patches_ms_median_top", percentile(totalTop, 0.5) / 1000.0},
                    {"with_patches_ms_median_bottom", percentile(totalBottom, 0.5) / 1000.0},
                    {"repeat", repeat},
                    {"out", outDir}};
    if(!outDir.empty())
      std::ofstream(fs::path(outDir) / "summary.json") << summary.dump(2) << "\n";
    if(jsonOut)
      std::cout << summary.dump() << std::endl;
    else if(!quiet)
      std::cout << "extract_candidates: " << processed << " frames (" << skipped << " skipped), candidates per frame "
                << m << " +- " << sd << " (max " << maxCount << "), candidate stage median "
                << percentile(stageTop, 0.5) / 1000.0 << " ms top / " << percentile(stageBottom, 0.5) / 1000.0
                << " ms bottom" << (outDir.empty() ? "" : ", written to " + outDir) << "\n";
  }
  catch(const std::exception& e)
  {
    std::cerr << "extract_candidates: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
