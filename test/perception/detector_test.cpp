// EarlyExitBallDetector through the ModuleManager, on hand-built BallCandidates
// and BallPatches holding real patches from config/models/test_vectors.bin.
// The patches are classified with eeball::cnn::BallNetwork directly first (exit-rejected,
// stage-2-rejected, accepted), so the expectations follow whatever weights are
// shipped instead of hard-coded numbers.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/TestVectors.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/perception/geometry/CameraGeometry.h"
#include "eeball/representations/BallCandidateDecisions.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPercept.h"

using Decision = BallCandidateDecision::Decision;
using Status = BallPercept::Status;

namespace
{
const std::string kModels = std::string(EEBALL_SOURCE_DIR) + "/config/models/";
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

Direct classify(const eeball::cnn::BallNetwork& net, const std::uint8_t* patch)
{
  eeball::cnn::Scratch s;
  Direct d;
  d.passedExit = net.detect(patch, s, d.r, &d.exit);
  if(!d.passedExit)
    d.r = net.stage2(s);  // detect leaves r untouched when the exit rejects; the features are still in s
  d.full = net.full(patch, s);
  return d;
}

const Data& data()
{
  static std::unique_ptr<Data> d = [] {
    auto p = std::make_unique<Data>(eeball::cnn::BallNetwork::load(kModels + "ball_stage1.eenn", kModels + "ball_stage2.eenn"),
                                    eeball::cnn::TestVectors::read(kModels + "test_vectors.bin"));
    const float ex = p->net.exitThreshold(), acc = p->net.acceptThreshold();
    int saturated = 0;  // confidence rounds to 1.0f: acceptThreshold = 1.0 would still accept these
    for(int i = 0; i < p->tv.count; ++i)
    {
      const Direct c = classify(p->net, p->tv.patch(i));
      // both paths must agree clearly, so a frame gives the same result with and without the exit
      const bool reject = c.r.confidence < acc - kMargin && c.full.confidence < acc - kMargin;
      const bool accept = c.r.confidence >= acc + kMargin && c.full.confidence >= acc + kMargin &&
                          c.r.confidence < 1.f && c.full.confidence < 1.f;  // < 1: acceptThreshold 1.0 rejects it
      if(c.exit < ex - kMargin && reject)
        p->exitRejected.push_back(i);
      else if(c.exit >= ex + kMargin && reject)
        p->stage2Rejected.push_back(i);
      else if(c.exit >= ex + kMargin && accept)
        p->accepted.push_back(i);
      saturated += c.r.confidence >= 1.f;
    }
    std::printf("test vectors: %d patches; exit-rejected %zu, stage-2-rejected %zu, accepted %zu, "
                "confidence 1.0f %d (exit threshold %.4f, accept threshold %.4f)\n",
                p->tv.count, p->exitRejected.size(), p->stage2Rejected.size(), p->accepted.size(), saturated, ex, acc);
    p->ok = p->exitRejected.size() >= 2 && p->stage2Rejected.size() >= 2 && p->accepted.size() >= 2;
    return p;
  }();
  return *d;
}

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

bool notRun(const BallCandidateDecision& d)
{
  return d.decision == Decision::notRun && d.exitConfidence == -1.f && d.confidence == -1.f;
}

Eigen::Vector2f imagePosition(const BallPatch& p, const eeball::cnn::Result& r)
{
  return {p.toImageX(r.x), p.toImageY(r.y)};
}

eeball::geometry::CameraModel camera(const Frame& f)
{
  eeball::geometry::CameraModel cam;
  cam.set(f.info, f.matrix);
  return cam;
}

/// Where the network puts the ball of candidate i must be below (or above) the horizon,
/// or the case tests nothing.
bool networkBallBelowHorizon(const Frame& f, int i, const eeball::cnn::Result& r)
{
  const Eigen::Vector2f p = imagePosition(f.patches.patches[i], r);
  return camera(f).imageToPlane(p.x(), p.y(), kBallRadius).has_value();
}

/// [exit-rejected, stage-2-rejected, accepted, accepted], the frame of cases 1, 2 and 6.
Frame mainFrame()
{
  const Data& d = data();
  Frame f;
  f.addRow({d.exitRejected[0], d.stage2Rejected[0], d.accepted[0], d.accepted[1]});
  return f;
}

/// The percept of a frame whose candidate i is accepted with the direct result r.
void checkAccepted(Detector& det, const Frame& f, int i, const eeball::cnn::Result& r, double positionTol)
{
  const BallPercept& p = det.percept();
  CHECK(p.seen);
  CHECK(p.status == Status::seen);
  CHECK(p.utime == f.image.utime && p.frameId == f.image.frameId && p.camera == f.image.camera);
  CHECK(p.candidates == static_cast<int>(f.candidates.candidates.size()));
  CHECK(p.candidatesTried == i + 1);
  // the network's (x, y) through the patch transform
  const Eigen::Vector2f expected = imagePosition(f.patches.patches[i], r);
  CHECK_NEAR(p.positionInImage.x(), expected.x(), positionTol);
  CHECK_NEAR(p.positionInImage.y(), expected.y(), positionTol);
  CHECK(det.decisions().size() > static_cast<std::size_t>(i));
  if(det.decisions().size() > static_cast<std::size_t>(i))
  {
    CHECK_NEAR(det.decisions()[i].ballX, p.positionInImage.x(), 0.0);
    CHECK_NEAR(det.decisions()[i].ballY, p.positionInImage.y(), 0.0);
  }
  // on the ground (ball centre at z = ballRadius), in front of the robot, where the ray meets it
  CHECK(p.positionOnField.allFinite());
  CHECK(p.positionOnField.x() > 0.5 && p.positionOnField.x() < 10.0);
  const auto ground = camera(f).imageToPlane(p.positionInImage.x(), p.positionInImage.y(), kBallRadius);
  CHECK(ground.has_value());
  if(ground)
  {
    CHECK_NEAR(p.positionOnField.x(), ground->x(), 1e-9);
    CHECK_NEAR(p.positionOnField.y(), ground->y(), 1e-9);
  }
  CHECK(std::isfinite(p.radiusInImage) && p.radiusInImage > 1.f && p.radiusInImage < 100.f);
}

// ---------------------------------------------------------------------------
// 1. The first accept ends the frame.
// ---------------------------------------------------------------------------
void firstAcceptEndsFrame()
{
  const Data& d = data();
  const Frame f = mainFrame();
  const Direct c0 = classify(d.net, d.tv.patch(d.exitRejected[0]));
  const Direct c1 = classify(d.net, d.tv.patch(d.stage2Rejected[0]));
  const Direct c2 = classify(d.net, d.tv.patch(d.accepted[0]));
  CHECK(networkBallBelowHorizon(f, 2, c2.r));

  Detector det;
  det.run(f);
  const BallPercept& p = det.percept();
  checkAccepted(det, f, 2, c2.r, 0.0);  // same network, same level: bit-identical
  CHECK(p.earlyExits == 1);
  CHECK(p.confidence == c2.r.confidence);

  const auto& ds = det.decisions();
  CHECK(ds.size() == 4);
  if(ds.size() != 4)
    return;
  CHECK(ds[0].decision == Decision::earlyExit);
  CHECK(ds[0].exitConfidence == c0.exit);
  CHECK(ds[0].confidence == -1.f);  // stage 2 never ran
  CHECK(ds[1].decision == Decision::rejected);
  CHECK(ds[1].exitConfidence == c1.exit);
  CHECK(ds[1].confidence == c1.r.confidence);
  CHECK(ds[2].decision == Decision::accepted);
  CHECK(ds[2].exitConfidence == c2.exit);
  CHECK(ds[2].confidence == c2.r.confidence);
  CHECK(notRun(ds[3]));  // after the accept: not even stage 1

  // The next frame on the same module starts afresh (no accept, decisions not carried over).
  Frame g;
  g.addRow({d.stage2Rejected[0]});
  det.run(g);
  CHECK(!det.percept().seen);
  CHECK(det.percept().status == Status::allRejected);
  CHECK(det.percept().candidatesTried == 1 && det.percept().earlyExits == 0);
  CHECK(det.decisions().size() == 1);
  if(!det.decisions().empty())
    CHECK(det.decisions()[0].decision == Decision::rejected);
  // ... and the frame after that sees the ball again.
  det.run(f);
  checkAccepted(det, f, 2, c2.r, 0.0);
  CHECK(det.decisions().size() == 4 && notRun(det.decisions()[3]));
}

// ---------------------------------------------------------------------------
// 2. useEarlyExit = false: the full CNN on every candidate, same answer.
// ---------------------------------------------------------------------------
void noEarlyExit()
{
  const Data& d = data();
  const Frame f = mainFrame();
  const int vecs[3] = {d.exitRejected[0], d.stage2Rejected[0], d.accepted[0]};
  Direct c[3];
  for(int i = 0; i < 3; ++i)
    c[i] = classify(d.net, d.tv.patch(vecs[i]));

  Detector det("useEarlyExit = false\n");
  det.run(f);
  const BallPercept& p = det.percept();
  // full and stage1 + stage2 compute the same network along different kernels: equal up to rounding
  checkAccepted(det, f, 2, c[2].r, 1e-3);
  CHECK_NEAR(p.positionInImage.x(), imagePosition(f.patches.patches[2], c[2].full).x(), 0.0);
  CHECK_NEAR(p.positionInImage.y(), imagePosition(f.patches.patches[2], c[2].full).y(), 0.0);
  CHECK(p.earlyExits == 0);
  CHECK(p.confidence == c[2].full.confidence);
  const auto& ds = det.decisions();
  CHECK(ds.size() == 4);
  if(ds.size() != 4)
    return;
  for(int i = 0; i < 3; ++i)
  {
    CHECK(ds[i].confidence == c[i].full.confidence);
    CHECK(ds[i].exitConfidence == -1.f);  // the exit head never ran
  }
  CHECK(ds[0].decision == Decision::rejected);  // not earlyExit: it went through the full CNN
  CHECK(ds[1].decision == Decision::rejected);
  CHECK(ds[2].decision == Decision::accepted);
  CHECK(notRun(ds[3]));
}

// ---------------------------------------------------------------------------
// 3. Nothing accepted, nothing to look at.
// ---------------------------------------------------------------------------
void allRejected()
{
  const Data& d = data();
  Frame f;
  f.addRow({d.exitRejected[0], d.stage2Rejected[0], d.exitRejected[1], d.stage2Rejected[1]});
  const float best = std::max(classify(d.net, d.tv.patch(d.stage2Rejected[0])).r.confidence,
                              classify(d.net, d.tv.patch(d.stage2Rejected[1])).r.confidence);
  Detector det;
  det.run(f);
  const BallPercept& p = det.percept();
  CHECK(!p.seen);
  CHECK(p.status == Status::allRejected);
  CHECK(p.candidates == 4 && p.candidatesTried == 4 && p.earlyExits == 2);
  CHECK(p.confidence == best);  // not seen: the best stage-2 confidence
  CHECK(p.positionInImage.isZero() && p.positionOnField.isZero());
  const auto& ds = det.decisions();
  CHECK(ds.size() == 4);
  if(ds.size() == 4)
  {
    CHECK(ds[0].decision == Decision::earlyExit && ds[2].decision == Decision::earlyExit);
    CHECK(ds[1].decision == Decision::rejected && ds[3].decision == Decision::rejected);
  }
}

void noCandidates()
{
  Frame f;
  Detector det;
  det.run(f);
  const BallPercept& p = det.percept();
  CHECK(!p.seen);
  CHECK(p.status == Status::noCandidates);
  CHECK(p.candidates == 0 && p.candidatesTried == 0 && p.earlyExits == 0);
  CHECK(p.confidence == 0.f);
  CHECK(p.utime == f.image.utime && p.frameId == f.image.frameId);
  CHECK(det.decisions().empty());
}

// ---------------------------------------------------------------------------
// 4. An invalid frame or camera pose: nothing is classified, nothing crashes.
// ---------------------------------------------------------------------------
void checkInvalid(Detector& det, const Frame& f)
{
  det.run(f);
  const BallPercept& p = det.percept();
  CHECK(!p.seen);
  CHECK(p.status == Status::invalidFrame);
  CHECK(p.candidatesTried == 0 && p.earlyExits == 0);
  CHECK(p.positionInImage.allFinite() && p.positionOnField.allFinite());
  CHECK(det.decisions().size() == f.candidates.candidates.size());
  for(const auto& dec : det.decisions())
    CHECK(notRun(dec));
}

void invalidFrame()
{
  const Data& d = data();
  const Direct c2 = classify(d.net, d.tv.patch(d.accepted[0]));
  Detector det;
  {
    Frame f = mainFrame();  // would see the ball
    f.image.valid = false;
    checkInvalid(det, f);
  }
  {
    Frame f = mainFrame();
    f.matrix.cameraToRobot.linear()(0, 0) = std::numeric_limits<double>::quiet_NaN();
    checkInvalid(det, f);
  }
  {
    Frame f = mainFrame();
    f.matrix.cameraToRobot.translation().z() = std::numeric_limits<double>::quiet_NaN();
    checkInvalid(det, f);
  }
  {
    Frame f = mainFrame();
    f.info.fx = 0.0;  // broken intrinsics
    checkInvalid(det, f);
  }
  {
    Frame f = mainFrame();
    f.matrix.valid = false;  // the receiver rejected the pose
    checkInvalid(det, f);
  }
  {
    Frame f = mainFrame();
    f.info.valid = false;  // the receiver rejected the intrinsics
    checkInvalid(det, f);
  }
  // a valid frame afterwards is processed normally
  const Frame f = mainFrame();
  det.run(f);
  checkAccepted(det, f, 2, c2.r, 0.0);
}

// ---------------------------------------------------------------------------
// 5. A ball above the horizon cannot lie on the ground.
// ---------------------------------------------------------------------------
void aboveHorizon()
{
  const Data& d = data();
  const Direct c0 = classify(d.net, d.tv.patch(d.accepted[0]));
  const Direct c1 = classify(d.net, d.tv.patch(d.accepted[1]));
  Detector det;
  {
    Frame f;
    f.add(d.accepted[0], 300.f, kAboveRow);
    CHECK(!networkBallBelowHorizon(f, 0, c0.r));
    det.run(f);
    const BallPercept& p = det.percept();
    CHECK(!p.seen);
    CHECK(p.status == Status::allRejected);
    CHECK(p.candidatesTried == 1);
    CHECK(p.confidence == c0.r.confidence);  // the network did accept it
    CHECK(det.decisions().size() == 1);
    if(det.decisions().size() == 1)
    {
      CHECK(det.decisions()[0].decision == Decision::rejected);
      CHECK(det.decisions()[0].confidence == c0.r.confidence);
    }
  }
  {
    // the search goes on after it: a ball below the horizon is still found, and the
    // percept's confidence is that ball's, even when the one above the horizon scored higher
    const bool firstHigher = c0.r.confidence > c1.r.confidence;
    const int high = firstHigher ? d.accepted[0] : d.accepted[1], low = firstHigher ? d.accepted[1] : d.accepted[0];
    const eeball::cnn::Result highR = firstHigher ? c0.r : c1.r, lowR = firstHigher ? c1.r : c0.r;
    CHECK(c0.r.confidence != c1.r.confidence);
    Frame f;
    f.add(high, 300.f, kAboveRow);
    f.add(low, 300.f, kBelowRow);
    CHECK(!networkBallBelowHorizon(f, 0, highR));
    CHECK(networkBallBelowHorizon(f, 1, lowR));
    det.run(f);
    checkAccepted(det, f, 1, lowR, 0.0);
    CHECK(det.percept().confidence == lowR.confidence);
    CHECK(det.decisions().size() == 2);
    if(det.decisions().size() == 2)
    {
      CHECK(det.decisions()[0].decision == Decision::rejected);
      CHECK(det.decisions()[1].decision == Decision::accepted);
    }
  }
}

// ---------------------------------------------------------------------------
// 6. Threshold parameters override the ones stored in the model files.
// ---------------------------------------------------------------------------
void thresholds()
{
  const Data& d = data();
  const Frame f = mainFrame();
  {
    // acceptThreshold 1.0: the picked balls (confidence < 1) are all rejected
    Detector det("acceptThreshold = 1.0\n");
    det.run(f);
    const BallPercept& p = det.percept();
    CHECK(!p.seen);
    CHECK(p.status == Status::allRejected);
    CHECK(p.candidatesTried == 4 && p.earlyExits == 1);
    const auto& ds = det.decisions();
    CHECK(ds.size() == 4);
    if(ds.size() == 4)
    {
      CHECK(ds[0].decision == Decision::earlyExit);  // the exit threshold is still the model's
      for(int i = 1; i < 4; ++i)
        CHECK(ds[i].decision == Decision::rejected);
    }
  }
  {
    // exitThreshold 0.0 alone: no exit, the stage-2 decisions stay the model's
    const Direct c0 = classify(d.net, d.tv.patch(d.exitRejected[0]));
    const Direct c2 = classify(d.net, d.tv.patch(d.accepted[0]));
    Detector det("exitThreshold = 0.0\n");
    det.run(f);
    checkAccepted(det, f, 2, c2.r, 0.0);
    CHECK(det.percept().earlyExits == 0);
    if(det.decisions().size() == 4)
    {
      CHECK(det.decisions()[0].decision == Decision::rejected);
      CHECK(det.decisions()[0].exitConfidence == c0.exit);
      CHECK(det.decisions()[0].confidence == c0.r.confidence);  // stage 2 on its stage-1 features
    }
  }
  {
    // both 0.0: every candidate reaches stage 2 and is accepted, so the first one wins
    const Direct c0 = classify(d.net, d.tv.patch(d.exitRejected[0]));
    CHECK(networkBallBelowHorizon(f, 0, c0.r));
    Detector det("acceptThreshold = 0.0\nexitThreshold = 0.0\n");
    det.run(f);
    checkAccepted(det, f, 0, c0.r, 0.0);
    CHECK(det.percept().earlyExits == 0);
    CHECK(det.percept().confidence == c0.r.confidence);
    if(det.decisions().size() == 4)
    {
      CHECK(det.decisions()[0].decision == Decision::accepted);
      for(int i = 1; i < 4; ++i)
        CHECK(notRun(det.decisions()[i]));
    }
    // ... unless it lies above the horizon: then the next one
    Frame g;
    g.add(d.exitRejected[0], 20.f, kAboveRow);
    g.add(d.stage2Rejected[0], 170.f, kBelowRow);
    g.add(d.accepted[0], 320.f, kBelowRow);
    const Direct c1 = classify(d.net, d.tv.patch(d.stage2Rejected[0]));
    CHECK(!networkBallBelowHorizon(g, 0, c0.r));
    CHECK(networkBallBelowHorizon(g, 1, c1.r));
    det.run(g);
    checkAccepted(det, g, 1, c1.r, 0.0);
    if(det.decisions().size() == 3)
    {
      CHECK(det.decisions()[0].decision == Decision::rejected);
      CHECK(det.decisions()[1].decision == Decision::accepted);
      CHECK(notRun(det.decisions()[2]));
    }
  }
}

// ---------------------------------------------------------------------------
// 8. mirrorCheck: from the gate on, the mean with the mirror image's confidence decides.
// ---------------------------------------------------------------------------
std::string number(float v)
{
  char b[32];
  std::snprintf(b, sizeof(b), "%.9g", static_cast<double>(v));  // round-trips through double to the same float
  return b;
}

/// A 32x32 RGB patch with its columns reversed (written here independently of the detector's).
std::array<std::uint8_t, 32 * 32 * 3> mirrored(const std::uint8_t* patch)
{
  std::array<std::uint8_t, 32 * 32 * 3> m{};
  for(int y = 0; y < 32; ++y)
    for(int x = 0; x < 32; ++x)
      for(int c = 0; c < 3; ++c)
        m[static_cast<std::size_t>((y * 32 + x) * 3 + c)] = patch[(y * 32 + 31 - x) * 3 + c];
  return m;
}

void mirrorCheck()
{
  const Data& d = data();
  const Frame f = mainFrame();
  // the expected scores, from the network directly: 0.5f * (patch + mirror image), stage 1 + stage 2 each
  float single[4], mean[4];
  for(int i = 0; i < 4; ++i)
  {
    const std::uint8_t* patch = f.patches.patches[static_cast<std::size_t>(i)].rgb.data();
    single[i] = classify(d.net, patch).r.confidence;
    mean[i] = 0.5f * (single[i] + classify(d.net, mirrored(patch).data()).r.confidence);  // stage 1 + 2 on each
  }
  const std::string on = "mirrorCheck = true\n";
  {
    // gate 0: every candidate past the exit is looked at again; threshold 1.0: none accepted
    Detector det(on + "mirrorGate = 0.0\nmirrorAcceptThreshold = 1.0\n");
    det.run(f);
    CHECK(!det.percept().seen && det.percept().status == Status::allRejected);
    const auto& ds = det.decisions();
    CHECK(ds.size() == 4);
    if(ds.size() == 4)
    {
      CHECK(ds[0].decision == Decision::earlyExit);
      for(int i = 1; i < 4; ++i)
      {
        CHECK(ds[i].decision == Decision::rejected);
        CHECK(ds[i].confidence == mean[i]);
      }
    }
  }
  {
    // gate at the model's accept threshold: candidate 1 (stage-2-rejected) stays below it and keeps its own
    // confidence, candidate 2 (a ball) is looked at again
    Detector det(on + "mirrorGate = " + number(d.net.acceptThreshold()) + "\nmirrorAcceptThreshold = 1.0\n");
    det.run(f);
    if(det.decisions().size() == 4)
    {
      CHECK(det.decisions()[1].decision == Decision::rejected && det.decisions()[1].confidence == single[1]);
      CHECK(det.decisions()[2].decision == Decision::rejected && det.decisions()[2].confidence == mean[2]);
    }
  }
  {
    // without the exit the patch and its mirror image both take the full CNN
    float fullMean[4];
    for(int i = 0; i < 4; ++i)
    {
      const std::uint8_t* patch = f.patches.patches[static_cast<std::size_t>(i)].rgb.data();
      fullMean[i] = 0.5f * (classify(d.net, patch).full.confidence + classify(d.net, mirrored(patch).data()).full.confidence);
    }
    Detector det(on + "useEarlyExit = false\nmirrorGate = 0.0\nmirrorAcceptThreshold = 1.0\n");
    det.run(f);
    if(det.decisions().size() == 4)
      for(int i = 0; i < 4; ++i)
        CHECK(det.decisions()[i].decision == Decision::rejected && det.decisions()[i].confidence == fullMean[i]);
  }
  {
    // gate 1.0: nothing reaches it, so nothing is accepted even at threshold 0
    Detector det(on + "mirrorGate = 1.0\nmirrorAcceptThreshold = 0.0\n");
    det.run(f);
    CHECK(!det.percept().seen);
    if(det.decisions().size() == 4)
      for(int i = 1; i < 4; ++i)
        CHECK(det.decisions()[i].decision == Decision::rejected && det.decisions()[i].confidence == single[i]);
  }
  {
    // threshold = candidate 2's mean: accepted with that score; one float above it: rejected
    Detector det(on + "mirrorGate = 0.0\nmirrorAcceptThreshold = " + number(mean[2]) + "\n");
    det.run(f);
    const bool firstBelow = mean[1] < mean[2];
    CHECK(firstBelow);  // the stage-2-rejected patch must stay below the ball's mean, or this tests nothing
    if(firstBelow && det.decisions().size() == 4)
    {
      CHECK(det.decisions()[2].decision == Decision::accepted);
      CHECK(det.percept().seen && det.percept().confidence == mean[2]);
      const Direct c2 = classify(d.net, d.tv.patch(d.accepted[0]));
      checkAccepted(det, f, 2, c2.r, 0.0);  // the centre stays the patch's own
    }
    Detector above(on + "mirrorGate = 0.0\nmirrorAcceptThreshold = " +
                   number(std::nextafter(mean[2], 2.f)) + "\n");
    above.run(f);
    if(above.decisions().size() == 4)
      CHECK(above.decisions()[2].decision == Decision::rejected);
  }
}
}  // namespace

/// Stage 1 in batches and lazily cut patches change nothing but the work: the same decisions and percept
/// as one candidate at a time with every patch cut up front; patches behind the search are never cut.
void batchedAndLazy()
{
  const Data& d = data();
  Frame f;
  std::vector<int> vecs;
  for(int i = 0; i < 12; ++i)  // 12 rejections (both kinds), then a ball, then 7 more candidates
    vecs.push_back(i % 2 ? d.exitRejected[i / 2 % d.exitRejected.size()] : d.stage2Rejected[i / 2 % d.stage2Rejected.size()]);
  vecs.push_back(d.accepted[0]);
  for(int i = 0; i < 7; ++i)
    vecs.push_back(d.accepted[(i + 1) % d.accepted.size()]);
  f.addRow(vecs);
  Detector one("stage1Batch = 1\n");
  one.run(f);
  CHECK(one.percept().seen && one.percept().candidatesTried == 13);

  // the same frame with lazy patches: pixels cut on demand from the test vectors, counted
  Frame lazy = f;
  std::vector<BallPatch> full = f.patches.patches;
  int cuts = 0;
  lazy.patches.cutPixels = [full, &cuts](BallPatch& p) {
    p.rgb = full[static_cast<std::size_t>(p.candidateIndex)].rgb;
    ++cuts;
  };
  for(BallPatch& p : lazy.patches.patches)
    p.rgb.fill(0);
  lazy.patches.hasPixels.assign(lazy.patches.patches.size(), 0);
  for(const auto& [params, wantCuts] : std::vector<std::pair<std::string, int>>{
        {"stage1Batch = 1\n", 13}, {"", 15}, {"stage1Batch = 64\n", 15}, {"stage1Batch = 3\n", 15}})
  {
    for(const Frame* frame : {&f, &lazy})
    {
      cuts = 0;
      Detector det(params);
      det.run(*frame);
      const BallPercept& a = det.percept();
      const BallPercept& b = one.percept();
      CHECK(a.seen == b.seen && a.candidatesTried == b.candidatesTried && a.earlyExits == b.earlyExits);
      CHECK(a.confidence == b.confidence && a.positionInImage == b.positionInImage);
      CHECK(det.decisions().size() == one.decisions().size());
      for(std::size_t i = 0; i < std::min(det.decisions().size(), one.decisions().size()); ++i)
      {
        const BallCandidateDecision &x = det.decisions()[i], &y = one.decisions()[i];
        CHECK(x.decision == y.decision && x.exitConfidence == y.exitConfidence && x.confidence == y.confidence);
      }
      if(frame == &lazy)
      {
        // batches 1, 2, 4, 8 ... up to stage1Batch: every patch of the batches the search reached
        CHECK(cuts == wantCuts);
        CHECK(det.patchesCut() == wantCuts);
      }
    }
  }
}

int main(int argc, char** argv)
{
  const char* which = argc > 1 ? argv[1] : "all";
  int matched = 0;
  auto want = [&](const char* n) {
    const bool w = !std::strcmp(which, "all") || !std::strcmp(which, n);
    matched += w;
    return w;
  };
  const std::string error = testing_support::thrownMessage([] { data(); });
  if(!error.empty() || !data().ok)
  {
    // the shipped networks or test vectors are missing, or too few patches of some class
    testing_support::fail(__FILE__, __LINE__, error.empty() ? "too few patches of some class in test_vectors.bin" : error);
    return testing_support::finish("perception detector_test");
  }
  if(want("first_accept_ends_frame"))
    firstAcceptEndsFrame();
  if(want("no_early_exit"))
    noEarlyExit();
  if(want("all_rejected"))
    allRejected();
  if(want("no_candidates"))
    noCandidates();
  if(want("invalid_frame"))
    invalidFrame();
  if(want("above_horizon"))
    aboveHorizon();
  if(want("thresholds"))
    thresholds();
  if(want("mirror_check"))
    mirrorCheck();
  if(want("batched_and_lazy"))
    batchedAndLazy();
  if(!matched)
    testing_support::fail(__FILE__, __LINE__, std::string("unknown case '") + which + "'");
  return testing_support::finish("perception detector_test");
}
