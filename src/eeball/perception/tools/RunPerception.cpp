// run_perception: runs the perception module graph on simulator frames read from files, as the
// perception process runs it on each camera frame, and writes one percept per frame.
// The graph: the providers of config/perception/candidates.toml (field colour, scan lines, field
// boundary, ball candidates, patches) plus BallPercept / BallCandidateDecisions =
// EarlyExitBallDetector. The tool itself writes Image, CameraInfo and CameraMatrix from each
// line of frames.jsonl (the simulator's camera pose), as test/consumer/main.cpp does.
// Used by eeball-evaluate-frames (python/eeball/evaluation/evaluate_frames.py).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "SimFrames.h"
#include "eeball/commandline/CommandLine.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/DataPaths.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/image/YuyvConversion.h"
#include "eeball/representations/BallPercept.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/FrameTiming.h"
#include "eeball/representations/Image.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
const char* statusName(BallPercept::Status s)
{
  switch(s)
  {
    case BallPercept::Status::seen: return "seen";
    case BallPercept::Status::noCandidates: return "no_candidates";
    case BallPercept::Status::allRejected: return "all_rejected";
    case BallPercept::Status::invalidFrame: return "invalid_frame";
  }
  return "?";
}

} // namespace

int main(int argc, char** argv)
{
  std::string simDir, outFile, configFile, modelsDir;
  long limit = -1;
  bool quiet = false;
  namespace cl = eeball::commandline;
  cl::CommandLine cmd("run_perception",
                      "Runs the perception module graph on simulator frames read from files, one percept per frame.",
                      "--sim DIR [--out FILE] [--config FILE] [--models DIR] [--limit N] [--quiet]");
  CLI::App& app = cmd.app();
  app.add_option("--sim", simDir, "simulator output (eeball-simulate --out DIR): DIR/frames.jsonl, images relative to DIR")
      ->required()->type_name("DIR");
  app.add_option("--out", outFile,
                 "one JSON line per frame (default: stdout): index, file, frame_id, camera, seen, x, y, radius, "
                 "confidence, status, candidates, tried, early_exits, us")
      ->type_name("FILE");
  app.add_option("--config", configFile,
                 "the candidate stage's graph and parameters (default: the data root's "
                 "config/perception/candidates.toml); BallPercept and BallCandidateDecisions are added as "
                 "EarlyExitBallDetector, its [parameters.EarlyExitBallDetector] are kept")
      ->type_name("FILE");
  app.add_option("--models", modelsDir,
                 "take DIR/ball_stage1.eenn and DIR/ball_stage2.eenn (default: the data root's config/models)")
      ->type_name("DIR");
  app.add_option("--limit", limit, "only the first N lines of frames.jsonl")->check(cl::integerIn(0, 1000000000))->type_name("N");
  app.add_flag("--quiet", quiet, "no progress lines");
  if(const auto exit = cmd.parse(argc, argv))
    return *exit;
  cv::setNumThreads(1);  // one core per camera process, as on the robot
  try
  {
    if(configFile.empty())
      configFile = eeball::framework::dataPath("config/perception/candidates.toml");
    toml::table file = eeball::framework::parseConfigFile(configFile);
    toml::table providers;
    if(const toml::table* p = file["providers"].as_table())
      providers = *p;
    providers.insert_or_assign("BallPercept", "EarlyExitBallDetector");
    providers.insert_or_assign("BallCandidateDecisions", "EarlyExitBallDetector");
    toml::table params;
    if(const toml::table* p = file["parameters"].as_table())
      params = *p;
    if(!modelsDir.empty())
    {
      toml::table det;
      if(const toml::table* d = params["EarlyExitBallDetector"].as_table())
        det = *d;
      det.insert_or_assign("stage1Model", fs::absolute(fs::path(modelsDir) / "ball_stage1.eenn").string());
      det.insert_or_assign("stage2Model", fs::absolute(fs::path(modelsDir) / "ball_stage2.eenn").string());
      params.insert_or_assign("EarlyExitBallDetector", det);
    }
    toml::table config;
    config.insert("providers", providers);
    config.insert("parameters", params);
    eeball::framework::ModuleManager graph(configFile, config, {"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
    eeball::framework::Blackboard& bb = graph.blackboard();
    Image& image = bb.get<Image>("Image");
    CameraInfo& info = bb.get<CameraInfo>("CameraInfo");
    CameraMatrix& matrix = bb.get<CameraMatrix>("CameraMatrix");
    bb.get<BallPrediction>("BallPrediction").valid = false;  // no ball model: every frame on its own
    const BallPercept& percept = bb.get<BallPercept>("BallPercept");
    const FrameTiming& timing = graph.timing();

    const std::vector<eeball::tools::SimFrame> frames = eeball::tools::readSimFrames(simDir, limit);
    std::ofstream outStream;
    if(!outFile.empty())
    {
      outStream.open(outFile);
      if(!outStream)
        throw std::runtime_error("cannot write " + outFile);
    }
    std::ostream& out = outFile.empty() ? std::cout : outStream;
    long index = 0, skipped = 0, seen = 0;
    cv::Mat pixels;  // the frame's file (NV12: the image's planes point into it)
    std::string why;
    for(const eeball::tools::SimFrame& f : frames)
    {
      json rec = {{"index", index}, {"file", f.name}, {"frame_id", f.frameId}, {"camera", f.camera}};
      ++index;
      if(!eeball::tools::loadFrame(f, pixels, image, info, matrix, why))
      {
        rec["status"] = "unreadable";
        rec["seen"] = false;
        out << rec.dump() << "\n";
        ++skipped;
        continue;
      }
      graph.runFrame();
      seen += percept.seen;
      rec["seen"] = percept.seen;
      rec["status"] = statusName(percept.status);
      rec["x"] = percept.positionInImage.x();
      rec["y"] = percept.positionInImage.y();
      rec["radius"] = percept.radiusInImage;
      rec["confidence"] = percept.confidence;
      rec["candidates"] = percept.candidates;
      rec["tried"] = percept.candidatesTried;
      rec["early_exits"] = percept.earlyExits;
      rec["us"] = timing.totalMicros;
      out << rec.dump() << "\n";
    }
    out.flush();
    if(!quiet)
      std::cerr << "run_perception: " << index << " frames (" << skipped << " unreadable), ball seen in " << seen
                << "\n";
  }
  catch(const std::exception& e)
  {
    std::cerr << "run_perception: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
