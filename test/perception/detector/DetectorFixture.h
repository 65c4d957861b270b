#pragma once
// The fixture of the detector's cases: EarlyExitBallDetector through the ModuleManager on hand-built
// BallCandidates and BallPatches holding real patches from config/models/test_vectors.bin. The
// patches are classified with eeball::cnn::BallNetwork directly first (exit-rejected,
// stage-2-rejected, accepted), so the expectations follow whatever weights are shipped instead of
// hard-coded numbers.
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "../../common/Check.h"
#include "../SyntheticScene.h"
#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/TestVectors.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/perception/geometry/CameraGeometry.h"
#include "eeball/representations/BallCandidateDecisions.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPercept.h"

namespace detector_test
{
using Decision = BallCandidateDecision::Decision;
using Status = BallPercept::Status;

extern const std::string kModels;
constexpr double kBallRadius = 0.05;  // the detector's default
constexpr float kMargin = 1e-3f;      // keep picked patches away from the thresholds (stable decisions)

// ---------------------------------------------------------------------------
// The shipped networks and test patches, and the patches picked by class.
// ---------------------------------------------------------------------------
struct Direct
{
  eeball::cnn::Result r;         ///< stage 2 after stage 1 (what the detector uses with the exit on), even if the exit rejects
  eeball::cnn::Result full;      ///< the full CNN (what it uses with useEarlyExit = false)
  float exit = 0.f;      ///< exit confidence
  bool passedExit = false;
};

struct Data
{
  Data(eeball::cnn::BallNetwork n, eeball::cnn::TestVectors t) : net(std::move(n)), tv(std::move(t)) {}
  eeball::cnn::BallNetwork net;
  eeball::cnn::TestVectors tv;
  std::vector<int> exitRejected;    ///< exit rejects; stage 2 and full would reject too
  std::vector<int> stage2Rejected;  ///< passes the exit, stage 2 (and full) rejects
  std::vector<int> accepted;        ///< passes the exit, stage 2 (and full) accepts, confidence < 1
  bool ok = false;
};

/// The network's results on one patch.
Direct classify(const eeball::cnn::BallNetwork& net, const std::uint8_t* patch);
/// The shipped networks and test vectors, the patches picked by class; throws when they are
/// missing or too few patches of some class are in test_vectors.bin.
const Data& data();

// ---------------------------------------------------------------------------
// A frame: camera 0.5 m above the ground pitched down by 0.12 rad (horizon at
// row ~172.5 of 480), and one 48 px box per candidate.
// ---------------------------------------------------------------------------
constexpr float kBelowRow = 280.f;  // box top row well below the horizon
constexpr float kAboveRow = 20.f;   // box bottom row (68) well above it
constexpr float kBox = 48.f;

struct Frame
{
  Image image;
  CameraInfo info = synthetic::info();
  CameraMatrix matrix = synthetic::pose(0.5, 0.12);
  BallCandidates candidates;
  BallPatches patches;

  Frame()
  {
    image.utime = 123456;
    image.frameId = 42;
    image.camera = CameraId::top;
    image.valid = true;
    image.yuyv = cv::Mat(info.height, info.width, CV_8UC2, cv::Scalar(128, 128));  // never read by the detector
  }

  /// Adds test vector `vec` as the next candidate, its box's top-left corner at (x0, y0).
  void add(int vec, float x0, float y0 = kBelowRow)
  {
    const int index = static_cast<int>(candidates.candidates.size());
    BallCandidate c;
    c.x = x0 + kBox / 2;
    c.y = y0 + kBox / 2;
    c.radius = kBox / (2 * 1.5f);  // the box side BallPatchProvider cuts: 2 * patchScale * radius
    c.score = 1.f - 0.1f * index;
    candidates.candidates.push_back(c);
    BallPatch p;
    std::memcpy(p.rgb.data(), data().tv.patch(vec), p.rgb.size());
    p.originX = x0;
    p.originY = y0;
    p.size = kBox;
    p.candidateIndex = index;
    patches.patches.push_back(p);
  }
  /// Boxes side by side along one row.
  void addRow(const std::vector<int>& vecs, float y0 = kBelowRow)
  {
    for(int v : vecs)
      add(v, 20.f + 150.f * static_cast<float>(candidates.candidates.size() % 4), y0);
  }
};

/// The detector alone on its own blackboard; the inputs are written by the test.
class Detector
{
public:
  explicit Detector(const std::string& params = "")
    : mm_("detector_test",
          toml::parse("[providers]\n"
                      "BallPercept = \"EarlyExitBallDetector\"\n"
                      "BallCandidateDecisions = \"EarlyExitBallDetector\"\n"
                      "[parameters.EarlyExitBallDetector]\n"
                      "stage1Model = '" + kModels + "ball_stage1.eenn'\n"
                      "stage2Model = '" + kModels + "ball_stage2.eenn'\n" + params),
          {"Image", "CameraInfo", "CameraMatrix", "BallCandidates", "BallPatches"})
  {
  }
  void run(const Frame& f)
  {
    eeball::framework::Blackboard& bb = mm_.blackboard();
    bb.get<Image>("Image") = f.image;
    bb.get<CameraInfo>("CameraInfo") = f.info;
    bb.get<CameraMatrix>("CameraMatrix") = f.matrix;
    bb.get<BallCandidates>("BallCandidates") = f.candidates;
    bb.get<BallPatches>("BallPatches") = f.patches;
    mm_.runFrame();
  }
  const BallPercept& percept() { return mm_.blackboard().get<BallPercept>("BallPercept"); }
  int patchesCut() { return mm_.blackboard().get<BallPatches>("BallPatches").cutCount(); }
  const std::vector<BallCandidateDecision>& decisions()
  {
    return mm_.blackboard().get<BallCandidateDecisions>("BallCandidateDecisions").decisions;
  }

private:
  eeball::framework::ModuleManager mm_;
};

bool notRun(const BallCandidateDecision& d);
Eigen::Vector2f imagePosition(const BallPatch& p, const eeball::cnn::Result& r);
eeball::geometry::CameraModel camera(const Frame& f);
/// Where the network puts the ball of candidate i must be below (or above) the horizon,
/// or the case tests nothing.
bool networkBallBelowHorizon(const Frame& f, int i, const eeball::cnn::Result& r);
/// [exit-rejected, stage-2-rejected, accepted, accepted], the frame of most cases.
Frame mainFrame();
/// The percept of a frame whose candidate i is accepted with the direct result r.
void checkAccepted(Detector& det, const Frame& f, int i, const eeball::cnn::Result& r, double positionTol);
} // namespace detector_test
