// A team's own program on the installed eeball package:
//  1. loads the installed networks through eeball::cnn and checks its scores against the Keras
//     test vectors of the source tree (config/models/test_vectors.bin: not installed);
//  2. runs the perception module graph (field colour ... EarlyExitBallDetector) in its own main()
//     on simulator frames (eeball-simulate --out DIR), feeding Image, CameraInfo and CameraMatrix
//     itself, and counts the balls found near the ground truth.
//   eeball_consumer SIM_DIR TEST_VECTORS      exit 0 when both parts hold, 1 otherwise
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/TestVectors.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/image/YuyvConversion.h"
#include "eeball/representations/BallPercept.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"

namespace fs = std::filesystem;

namespace
{
const fs::path models = fs::path(EEBALL_DATA_DIR) / "config" / "models";

int checkNetwork(const fs::path& testVectors)
{
  const auto net = eeball::cnn::BallNetwork::load(models / "ball_stage1.eenn", models / "ball_stage2.eenn");
  const auto tv = eeball::cnn::TestVectors::read(testVectors);
  eeball::cnn::Scratch scratch;
  int bad = 0;
  double worst = 0;
  for(int i = 0; i < tv.count; ++i)
  {
    const eeball::cnn::Result r = net.full(tv.patch(i), scratch);
    const double err = std::abs(r.confidence - tv.full[3 * i]);
    worst = std::max(worst, err);
    bad += err > 1e-3;
  }
  std::printf("network (%s): %d test patches, max |confidence - Keras| = %.2g, %d off\n",
              eeball::cnn::levelName(net.level()), tv.count, worst, bad);
  return tv.count > 0 && bad == 0 ? 0 : 1;
}

const char* kGraph = R"(
[providers]
FieldColor = "FieldColorProvider"
ScanLines = "ScanLinesProvider"
FieldBoundary = "FieldBoundaryProvider"
BallCandidates = "BallCandidateProvider"
BallPatches = "BallPatchProvider"
BallPercept = "EarlyExitBallDetector"
BallCandidateDecisions = "EarlyExitBallDetector"
)";

int runGraph(const fs::path& simDir)
{
  const fs::path configPath = fs::temp_directory_path() / "eeball_consumer.modules.toml";
  std::ofstream(configPath) << kGraph;
  // the process, not a module, writes these before each frame (BallPrediction: none, every frame on its own)
  eeball::framework::ModuleManager graph(configPath.string(), {"Image", "CameraInfo", "CameraMatrix", "BallPrediction"});
  eeball::framework::Blackboard& bb = graph.blackboard();
  Image& image = bb.get<Image>("Image");
  CameraInfo& info = bb.get<CameraInfo>("CameraInfo");
  CameraMatrix& matrix = bb.get<CameraMatrix>("CameraMatrix");
  const BallPercept& percept = bb.get<BallPercept>("BallPercept");

  std::ifstream in(simDir / "frames.jsonl");
  int frames = 0, balls = 0, found = 0, wrong = 0;
  for(std::string line; std::getline(in, line);)
  {
    const nlohmann::json f = nlohmann::json::parse(line);
    const cv::Mat bgr = cv::imread((simDir / f["file"].get<std::string>()).string(), cv::IMREAD_COLOR);
    if(bgr.empty())
      continue;
    eeball::bgrToYuyv(bgr, image.yuyv);
    image.valid = true;
    image.frameId = f["frame_id"];
    image.utime = f["utime"];
    image.camera = info.camera = f["camera"].get<int>() == 1 ? CameraId::bottom : CameraId::top;
    info.width = bgr.cols;
    info.height = bgr.rows;
    info.fx = f["fx"];
    info.fy = f["fy"];
    info.cx = f["cx"];
    info.cy = f["cy"];
    info.valid = true;
    const auto r = f["rotation"].get<std::vector<double>>();
    const auto t = f["translation"].get<std::vector<double>>();
    matrix.setPose(r.data(), t.data());
    matrix.valid = true;
    graph.runFrame();
    ++frames;

    const nlohmann::json& gt = f["ground_truth"];
    const bool ball = gt.value("ball_visible", false) && gt.value("visible_fraction", 0.0) >= 0.5 &&
                      gt.value("radius", 0.0) >= 5.0;
    balls += ball;
    if(percept.seen)
    {
      const bool near = gt.value("ball_visible", false) &&
                        std::hypot(percept.positionInImage.x() - gt["center"][0].get<double>(),
                                   percept.positionInImage.y() - gt["center"][1].get<double>()) <=
                            std::max(4.0, gt["radius"].get<double>());
      found += near && ball;
      wrong += !near;
    }
  }
  std::printf("graph: %d frames, %d clearly visible balls, %d found, %d accepts away from the ball\n", frames, balls,
              found, wrong);
  // the detector's recall on such balls is far above a half; a working graph cannot find none
  return frames > 0 && balls > 0 && 2 * found >= balls && wrong == 0 ? 0 : 1;
}
} // namespace

int main(int argc, char** argv)
{
  if(argc != 3 || std::string(argv[1]) == "--help")
  {
    std::printf("usage: eeball_consumer SIM_DIR TEST_VECTORS   (a folder written by eeball-simulate --out; "
                "the networks' test_vectors.bin)\n");
    return argc >= 2 && std::string(argv[1]) == "--help" ? 0 : 2;
  }
  try
  {
    const int network = checkNetwork(argv[2]);
    const int graph = runGraph(argv[1]);
    return network || graph ? 1 : 0;
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "eeball_consumer: %s\n", e.what());
    return 1;
  }
}
