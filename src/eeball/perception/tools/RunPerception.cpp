// run_perception: runs the perception module graph on simulator frames read from files, as the
// perception process runs it on each camera frame, and writes one percept per frame.
// The graph: the providers of config/perception/candidates.toml (field colour, scan lines, field
// boundary, ball candidates, patches) plus BallPercept / BallCandidateDecisions =
// EarlyExitBallDetector. The tool itself writes Image, CameraInfo and CameraMatrix from each
// line of frames.jsonl (the simulator's camera pose), as test/consumer/main.cpp does.
// Used by eeball-evaluate-frames (python/eeball/evaluation/evaluate_frames.py).
//
// --track runs the loop of the robot in the same process, frame after frame, so that a sequence's result does
// not depend on LCM timing: after each frame the ball model (BallModelProvider with the parameters of
// config/localization.modules.toml) takes the percept, with the odometry of the frame's robot state, and the
// next frame's graph gets it back (IncomingBallModel -> BallPredictionProvider -> the candidate stage and the
// detector), as the perception process gets BALL_MODEL. --no-feedback keeps the model running (its track is
// written) but gives the graph nothing back: the same frames judged one by one. Used by
// eeball-evaluate-sequences (python/eeball/evaluation/evaluate_sequences.py).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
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
#include "eeball/kinematics/NaoKinematics.h"
#include "eeball/representations/BallModel.h"
#include "eeball/cnn/BallNetwork.h"
#include "eeball/representations/BallCandidateDecisions.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPercept.h"
#include "eeball/representations/BallPerceptInput.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/IncomingBallModel.h"
#include "eeball/representations/RobotOdometry.h"
#include "eeball/representations/RobotStates.h"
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
  std::string simDir, outFile, configFile, modelsDir, modelConfigFile;
  long limit = -1;
  bool quiet = false, track = false, noFeedback = false, detail = false;
  namespace cl = eeball::commandline;
  cl::CommandLine cmd("run_perception",
                      "Runs the perception module graph on simulator frames read from files, one percept per frame.",
                      "--sim DIR [--out FILE] [--config FILE] [--models DIR] [--limit N] [--detail] [--quiet] [--track [--no-feedback] [--model-config FILE]]");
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
  app.add_flag("--detail", detail,
               "also every candidate (cands: [x, y, radius]) and the detector's decision and CNN outputs for each "
               "(decisions: [decision, exit confidence, confidence, ball x, ball y]; decision 0 not run, 1 early exit, "
               "2 rejected, 3 accepted), and the CNN level in a first line {\"level\": ...} "
               "(scripts/cross-test.sh compares two builds)");
  app.add_flag("--quiet", quiet, "no progress lines");
  app.add_flag("--track", track,
               "the ball model in the loop (frames in time order, e.g. eeball-simulate --scenario): BallPrediction = "
               "BallPredictionProvider fed by the model after every frame; each line also has by_prediction, "
               "prediction {x, y, radius, sigma, gate, weight} (or null) and model {valid, x, y, vx, vy} after the "
               "frame's update");
  app.add_flag("--no-feedback", noFeedback, "with --track: the model runs, the graph gets no prediction");
  app.add_option("--model-config", modelConfigFile,
                 "the ball model's parameters (default: the data root's config/localization.modules.toml)")
      ->type_name("FILE");
  if(const auto exit = cmd.parse(argc, argv))
    return *exit;
  const bool feedback = !noFeedback;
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
    if(track)
      providers.insert_or_assign("BallPrediction", "BallPredictionProvider");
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
    std::set<std::string> external{"Image", "CameraInfo", "CameraMatrix"};
    if(track)
      external.insert({"IncomingBallModel", "RobotStates"});
    else
      external.insert("BallPrediction");
    eeball::framework::ModuleManager graph(configFile, config, external);
    eeball::framework::Blackboard& bb = graph.blackboard();
    Image& image = bb.get<Image>("Image");
    CameraInfo& info = bb.get<CameraInfo>("CameraInfo");
    CameraMatrix& matrix = bb.get<CameraMatrix>("CameraMatrix");
    const BallPrediction& prediction = bb.get<BallPrediction>("BallPrediction");  // without --track: invalid
    const BallPercept& percept = bb.get<BallPercept>("BallPercept");
    const BallCandidates& candidates = bb.get<BallCandidates>("BallCandidates");
    const BallCandidateDecisions& decisions = bb.get<BallCandidateDecisions>("BallCandidateDecisions");
    const FrameTiming& timing = graph.timing();

    // --track: the ball model in the same process, as the localization process runs it
    std::unique_ptr<eeball::framework::ModuleManager> localization;
    IncomingBallModel* incomingModel = nullptr;
    RobotStates* robotStates = nullptr;
    BallPerceptInput* perceptInput = nullptr;
    RobotOdometry* odometry = nullptr;
    const BallModel* model = nullptr;
    BallEvidence evidence;
    if(track)
    {
      if(modelConfigFile.empty())
        modelConfigFile = eeball::framework::dataPath("config/localization.modules.toml");
      localization = std::make_unique<eeball::framework::ModuleManager>(
          modelConfigFile, std::set<std::string>{"BallPerceptInput", "RobotOdometry"});
      perceptInput = &localization->blackboard().get<BallPerceptInput>("BallPerceptInput");
      odometry = &localization->blackboard().get<RobotOdometry>("RobotOdometry");
      model = &localization->blackboard().get<BallModel>("BallModel");
      incomingModel = &bb.get<IncomingBallModel>("IncomingBallModel");
      robotStates = &bb.get<RobotStates>("RobotStates");
    }

    const std::vector<eeball::tools::SimFrame> frames = eeball::tools::readSimFrames(simDir, limit);
    std::ofstream outStream;
    if(!outFile.empty())
    {
      outStream.open(outFile);
      if(!outStream)
        throw std::runtime_error("cannot write " + outFile);
    }
    std::ostream& out = outFile.empty() ? std::cout : outStream;
    if(detail)
    {
      // the level EarlyExitBallDetector runs: its parameter, "auto" = the best this CPU supports
      std::string level = "auto";
      if(const toml::table* d = params["EarlyExitBallDetector"].as_table())
        level = (*d)["level"].value_or(level);
      eeball::cnn::Level lv = eeball::cnn::bestAvailableLevel();
      if(level != "auto" && !eeball::cnn::levelFromName(level, lv))
        throw std::runtime_error("EarlyExitBallDetector.level: unknown level '" + level + "'");
      out << json{{"level", eeball::cnn::levelName(lv)}}.dump() << "\n";
    }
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
      if(track && f.hasOdometry && (robotStates->states.empty() || robotStates->states.back().utime < f.utime))
      {
        eeball::kinematics::RobotState state;  // only its odometry matters here (the pose comes with the frame)
        state.utime = f.utime;
        state.odometry = Eigen::Vector3d(f.odometry[0], f.odometry[1], f.odometry[2]);
        robotStates->states.push_back(state);
        if(robotStates->states.size() > 64)
          robotStates->states.erase(robotStates->states.begin());
        ++robotStates->version;
      }
      if(track && feedback)
      {
        incomingModel->model = *model;
        incomingModel->received = true;
        ++incomingModel->messages;
        incomingModel->evidence = evidence;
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
      if(track)
      {
        evidence.note(percept);
        *perceptInput = BallPerceptInput{f.utime, true, percept};
        *odometry = RobotOdometry{};
        if(f.hasOdometry)
        {
          odometry->valid = true;
          odometry->utime = f.utime;
          odometry->translation = Eigen::Vector2d(f.odometry[0], f.odometry[1]);
          odometry->rotation = f.odometry[2];
        }
        localization->runFrame();
        rec["by_prediction"] = percept.byPrediction;
        if(prediction.valid)
          rec["prediction"] = {{"x", prediction.x}, {"y", prediction.y}, {"radius", prediction.radius},
                               {"sigma", prediction.sigma}, {"gate", prediction.gate}, {"weight", prediction.weight}};
        else
          rec["prediction"] = nullptr;
        rec["model"] = {{"valid", model->valid}, {"x", model->position.x()}, {"y", model->position.y()},
                        {"vx", model->velocity.x()}, {"vy", model->velocity.y()}};
      }
      if(detail)
      {
        json cands = json::array(), decs = json::array();
        for(const BallCandidate& c : candidates.candidates)
          cands.push_back({c.x, c.y, c.radius});
        for(const BallCandidateDecision& d : decisions.decisions)
          decs.push_back({static_cast<int>(d.decision), d.exitConfidence, d.confidence, d.ballX, d.ballY});
        rec["cands"] = std::move(cands);
        rec["decisions"] = std::move(decs);
      }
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
