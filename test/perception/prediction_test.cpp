// BallPredictionProvider: the ball model propagated to the image's time (ball motion, the robot's odometry),
// projected with the image's camera matrix; invalid without a usable model; the evidence weight (only accepts
// at the plain threshold confirm, and it decays). EarlyExitBallDetector's lower threshold inside a confirmed
// prediction, on real patches of config/models/test_vectors.bin whose confidences come from the shipped
// networks (no hard-coded numbers).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/TestVectors.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/modeling/BallMotion.h"
#include "eeball/perception/geometry/CameraGeometry.h"
#include "eeball/representations/BallCandidateDecisions.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPercept.h"
#include "eeball/representations/BallPrediction.h"
#include "eeball/representations/IncomingBallModel.h"
#include "eeball/representations/RobotStates.h"

namespace
{
const std::string kModels = std::string(EEBALL_SOURCE_DIR) + "/config/models/";
constexpr int64_t kT0 = 10'000'000;  // µs

/// BallPredictionProvider alone; the process's inputs written by the test.
struct Predictor
{
  explicit Predictor(const std::string& params = "")
    : mm("prediction_test",
         toml::parse("[providers]\nBallPrediction = \"BallPredictionProvider\"\n[parameters.BallPredictionProvider]\n" + params),
         {"Image", "CameraInfo", "CameraMatrix", "IncomingBallModel", "RobotStates"})
  {
    Image& image = bb().get<Image>("Image");
    image.valid = true;
    image.utime = kT0;
    bb().get<CameraInfo>("CameraInfo") = synthetic::info();
    bb().get<CameraMatrix>("CameraMatrix") = synthetic::pose(0.5, 0.3);
  }
  eeball::framework::Blackboard& bb() { return mm.blackboard(); }
  IncomingBallModel& in() { return bb().get<IncomingBallModel>("IncomingBallModel"); }
  /// A confirmed, still ball at (x, y), last seen at kT0, estimated at kT0.
  void model(double x, double y, double vx = 0, double vy = 0)
  {
    BallModel& m = in().model;
    m = BallModel{};
    m.valid = true;
    m.utime = m.lastSeenUtime = kT0;
    m.position = {x, y};
    m.velocity = {vx, vy};
    m.covariance = Eigen::Matrix4d::Identity() * 1e-4;
  }
  const BallPrediction& run(int64_t imageUtime = kT0)
  {
    bb().get<Image>("Image").utime = imageUtime;
    mm.runFrame();
    return bb().get<BallPrediction>("BallPrediction");
  }
  eeball::geometry::CameraModel camera()
  {
    eeball::geometry::CameraModel c;
    c.set(bb().get<CameraInfo>("CameraInfo"), bb().get<CameraMatrix>("CameraMatrix"));
    return c;
  }
  eeball::framework::ModuleManager mm;
};

void checkAt(Predictor& p, const BallPrediction& b, const Eigen::Vector2d& ground, double tol)
{
  const auto uv = p.camera().robotToImage(Eigen::Vector3d(ground.x(), ground.y(), 0.05));
  CHECK(b.valid && uv.has_value());
  if(!b.valid || !uv)
    return;
  CHECK_NEAR(b.x, uv->x(), tol);
  CHECK_NEAR(b.y, uv->y(), tol);
  const auto r = p.camera().sphereRadiusInImage(Eigen::Vector3d(ground.x(), ground.y(), 0.05), 0.05);
  CHECK(r.has_value());
  if(r)
    CHECK_NEAR(b.radius, *r, 0.05);
  CHECK_NEAR(b.distance, ground.norm(), 1e-3);
}

void projection()
{
  Predictor p;
  p.model(1.5, 0.2);
  const BallPrediction b = p.run();  // a copy: the next run overwrites the blackboard's
  checkAt(p, b, {1.5, 0.2}, 1e-3);
  CHECK(b.sigma >= 2.f && b.sigma < 10.f);  // 1 cm std at 1.5 m: a few px, at least the floor
  CHECK_NEAR(b.gate, 3.0 * b.sigma, 1e-4);
  CHECK(b.weight == 0.f);                   // no accepts yet: a box only

  // a rolling ball, the image 200 ms after the estimate: the ball model's own motion
  p.model(1.5, 0.0, -1.0, 0.5);
  Eigen::Vector2d pos(1.5, 0.0), vel(-1.0, 0.5);
  Eigen::Matrix4d cov = Eigen::Matrix4d::Identity() * 1e-4;
  eeball::modeling::propagateBall(pos, vel, cov, 0.2, 0.35, 0.4);
  CHECK(std::fabs(pos.x() - 1.3) < 0.01 && pos.x() > 1.3);  // friction: a little less than 0.2 m
  const BallPrediction& r = p.run(kT0 + 200'000);
  checkAt(p, r, pos, 1e-3);
  CHECK(r.sigma > b.sigma);                 // uncertainty grows with the time propagated
  CHECK(r.ageUs == 200'000);
}

void odometry()
{
  Predictor p;
  p.model(2.0, 0.0);
  RobotStates& s = p.bb().get<RobotStates>("RobotStates");
  eeball::kinematics::RobotState a, b;
  a.utime = kT0;
  a.odometry = Eigen::Vector3d(5.0, 1.0, 0.5);  // anywhere in the odometry frame
  b.utime = kT0 + 100'000;
  // 0.3 m forward along the robot's heading, turned left by 0.1 rad
  b.odometry = Eigen::Vector3d(5.0 + 0.3 * std::cos(0.5), 1.0 + 0.3 * std::sin(0.5), 0.6);
  s.states = {a, b};
  ++s.version;
  const BallPrediction& r = p.run(kT0 + 100'000);
  const Eigen::Vector2d expect = Eigen::Rotation2Dd(-0.1) * (Eigen::Vector2d(2.0, 0.0) - Eigen::Vector2d(0.3, 0.0));
  checkAt(p, r, expect, 1e-3);
  // no robot state near the model's time: nothing compensated (the ball where the model had it)
  s.states = {b};
  ++s.version;
  checkAt(p, p.run(kT0 + 100'000), {2.0, 0.0}, 1e-3);
}

void invalid()
{
  Predictor p;
  p.run();
  CHECK(!p.run().valid);                    // no model received
  p.model(1.5, 0.0);
  p.in().model.valid = false;
  CHECK(!p.run().valid);                    // the model has no ball
  p.model(1.5, 0.0);
  CHECK(p.run().valid);
  CHECK(!p.run(kT0 + 1'600'000).valid);     // unseen for longer than maxUnseenMs (1500)
  p.in().model.utime = kT0 + 1'000'000;     // estimate fresh, but the last percept 1.6 s ago
  CHECK(!p.run(kT0 + 1'600'000).valid);
  p.model(1.5, 0.0);
  p.in().model.lastSeenUtime = kT0 + 500'000;
  CHECK(!p.run(kT0 + 500'000).valid);       // the estimate 500 ms older than the image: a stale stream
  p.model(-1.0, 0.0);
  CHECK(!p.run().valid);                    // behind the camera
  p.model(1.5, 3.0);
  CHECK(!p.run().valid);                    // beside the image
  p.model(1.5, 0.0);
  p.in().model.position.x() = std::nan("");
  CHECK(!p.run().valid);                    // a broken model
  p.model(1.5, 0.0);
  p.bb().get<CameraMatrix>("CameraMatrix").valid = false;
  CHECK(!p.run().valid);                    // no camera pose
  Predictor off("enabled = false\n");
  off.model(1.5, 0.0);
  CHECK(!off.run().valid);
}

BallPercept accept(int64_t utime, bool byPrediction = false)
{
  BallPercept b;
  b.seen = true;
  b.utime = utime;
  b.byPrediction = byPrediction;
  return b;
}

void evidence()
{
  Predictor p;
  p.model(1.5, 0.0);
  BallEvidence& e = p.in().evidence;
  e.note(accept(kT0 - 100'000));
  CHECK(p.run().valid && p.run().weight == 0.f);          // one independent accept does not confirm
  e.note(accept(kT0 - 50'000, true));
  e.note(accept(kT0 - 40'000, true));
  CHECK(p.run().weight == 0.f);                           // nor do accepts that needed the prediction
  CHECK(e.byPrediction == 2 && e.independent == 1);
  e.note(accept(kT0));
  CHECK_NEAR(p.run().weight, 1.0, 1e-6);                  // confirmed just now
  p.in().model.utime = p.in().model.lastSeenUtime = kT0 + 500'000;
  CHECK_NEAR(p.run(kT0 + 500'000).weight, 0.5, 1e-6);     // decays over evidenceDecayMs (1000)
  p.in().model.utime = p.in().model.lastSeenUtime = kT0 + 1'200'000;
  const BallPrediction& late = p.run(kT0 + 1'200'000);
  CHECK(late.valid && late.weight == 0.f);                // the box stays, the lower threshold is gone

  Predictor strict("minIndependentAccepts = 3\nmaxWeightSigmaPx = 1.0\n");
  strict.model(1.5, 0.0);
  for(int k = 0; k < 3; ++k)
    strict.in().evidence.note(accept(kT0 - 20'000 * k));
  CHECK(strict.run().valid && strict.run().weight == 0.f); // too uncertain (sigma >= 2 px floor > 1 px)
}

// ---------------------------------------------------------------------------
// The detector inside a prediction.
// ---------------------------------------------------------------------------
struct Patches
{
  eeball::cnn::BallNetwork net = eeball::cnn::BallNetwork::load(kModels + "ball_stage1.eenn", kModels + "ball_stage2.eenn");
  eeball::cnn::TestVectors tv = eeball::cnn::TestVectors::read(kModels + "test_vectors.bin");
  int nearMiss = -1;    ///< passes the exit, rejected by stage 2 by a clear margin, confidence > 0.05
  int exitReject = -1;  ///< the exit rejects it
  float nearMissConfidence = 0.f;
  Patches()
  {
    eeball::cnn::Scratch s;
    const float acc = net.acceptThreshold(), ex = net.exitThreshold();
    for(int i = 0; i < tv.count; ++i)
    {
      eeball::cnn::Result r;
      float exit = 0.f;
      const bool passed = net.detect(tv.patch(i), s, r, &exit);
      if(!passed && exit < ex - 1e-3f && exitReject < 0)
        exitReject = i;
      if(passed && r.confidence < acc - 0.05f && r.confidence > 0.05f && r.confidence > nearMissConfidence)
      {
        nearMiss = i;
        nearMissConfidence = r.confidence;
      }
    }
  }
};

struct DetectorRun
{
  explicit DetectorRun(const std::string& params)
    : mm("prediction_test",
         toml::parse("[providers]\nBallPercept = \"EarlyExitBallDetector\"\nBallCandidateDecisions = \"EarlyExitBallDetector\"\n"
                     "[parameters.EarlyExitBallDetector]\nstage1Model = '" + kModels + "ball_stage1.eenn'\n"
                     "stage2Model = '" + kModels + "ball_stage2.eenn'\n" + params),
         {"Image", "CameraInfo", "CameraMatrix", "BallCandidates", "BallPatches", "BallPrediction"})
  {
  }
  /// one candidate: test vector vec in a 48 px box at (x0, 280)
  const BallPercept& run(const Patches& p, int vec, const BallPrediction& prediction, float x0 = 300.f)
  {
    eeball::framework::Blackboard& bb = mm.blackboard();
    Image& image = bb.get<Image>("Image");
    image.valid = true;
    image.utime = kT0;
    const CameraInfo info = synthetic::info();
    image.yuyv = cv::Mat(info.height, info.width, CV_8UC2, cv::Scalar(128, 128));
    bb.get<CameraInfo>("CameraInfo") = info;
    bb.get<CameraMatrix>("CameraMatrix") = synthetic::pose(0.5, 0.12);
    BallCandidates& c = bb.get<BallCandidates>("BallCandidates");
    c.candidates = {BallCandidate{x0 + 24.f, 304.f, 16.f, 1.f, BallCandidate::Source::prediction}};
    BallPatches& patches = bb.get<BallPatches>("BallPatches");
    BallPatch patch;
    std::memcpy(patch.rgb.data(), p.tv.patch(vec), patch.rgb.size());
    patch.originX = x0;
    patch.originY = 280.f;
    patch.size = 48.f;
    patch.candidateIndex = 0;
    patches.patches = {patch};
    bb.get<BallPrediction>("BallPrediction") = prediction;
    mm.runFrame();
    return bb.get<BallPercept>("BallPercept");
  }
  eeball::framework::ModuleManager mm;
};

void detectorThreshold()
{
  const Patches p;
  CHECK(p.nearMiss >= 0 && p.exitReject >= 0);
  if(p.nearMiss < 0 || p.exitReject < 0)
    return;
  const float acc = p.net.acceptThreshold(), c = p.nearMissConfidence;
  const float low = c - 0.02f;  // the lower threshold just under this patch's confidence
  BallPrediction pred;
  pred.valid = true;
  pred.x = 324.f;
  pred.y = 304.f;
  pred.radius = 16.f;
  pred.sigma = 10.f;
  pred.gate = 40.f;  // holds the candidate and wherever the network puts the ball in its box
  pred.weight = 1.f;
  // the lowered threshold with the gate bounded by k predicted radii (0: the prediction's gate as it is)
  auto lowered = [low](double k) {
    char params[128];
    std::snprintf(params, sizeof params, "predictionAcceptThreshold = %.6f\npredictionGateRadii = %.1f\n", low, k);
    return std::string(params);
  };
  const std::string params = lowered(0.0);
  DetectorRun det(params);

  const BallPercept& full = det.run(p, p.nearMiss, pred);
  CHECK(full.seen && full.byPrediction);                   // inside a confirmed prediction: accepted
  CHECK(full.confidence == c);
  pred.weight = 0.f;
  CHECK(!det.run(p, p.nearMiss, pred).seen);               // weight 0: the plain threshold
  // weight w: threshold acc - w (acc - low); the patch is accepted exactly when c reaches it
  for(float w : {0.25f, 0.5f, 0.75f, 0.95f})
  {
    pred.weight = w;
    const bool expect = c >= acc - w * (acc - low);
    CHECK(det.run(p, p.nearMiss, pred).seen == expect);
  }
  pred.weight = 1.f;
  CHECK(!det.run(p, p.nearMiss, pred, 100.f).seen);        // the candidate outside the gate
  pred.valid = false;
  CHECK(!det.run(p, p.nearMiss, pred).seen);               // no prediction

  // an exit-rejected patch inside the prediction: stage 2 runs on it (predictionSkipsExit) ...
  pred.valid = true;
  det.run(p, p.exitReject, pred);
  const auto& ds = det.mm.blackboard().get<BallCandidateDecisions>("BallCandidateDecisions").decisions;
  CHECK(ds.size() == 1 && ds[0].decision != BallCandidateDecision::Decision::earlyExit && ds[0].confidence >= 0.f);
  // ... and not without the option
  DetectorRun keepExit(params + "predictionSkipsExit = false\n");
  keepExit.run(p, p.exitReject, pred);
  const auto& ks = keepExit.mm.blackboard().get<BallCandidateDecisions>("BallCandidateDecisions").decisions;
  CHECK(ks.size() == 1 && ks[0].decision == BallCandidateDecision::Decision::earlyExit);
  // predictionAcceptThreshold < 0 (off): never lowered
  DetectorRun off("predictionAcceptThreshold = -1\n");
  CHECK(!off.run(p, p.nearMiss, pred).seen);
  // predictionGateRadii bounds the gate by the predicted radius (16 px): the candidate 20 px from the
  // prediction, a 70 px gate (it holds the whole 48 px box: wherever the network puts the ball)
  pred.x = 304.f;
  pred.gate = 70.f;
  CHECK(det.run(p, p.nearMiss, pred).seen);
  DetectorRun fourRadii(lowered(4.0));  // 64 px: the whole box
  CHECK(fourRadii.run(p, p.nearMiss, pred).seen);
  DetectorRun oneRadius(lowered(1.0));  // 16 px: not the candidate
  CHECK(!oneRadius.run(p, p.nearMiss, pred).seen);
  pred.radius = 0.f;  // no predicted radius: the gate as it is
  CHECK(oneRadius.run(p, p.nearMiss, pred).seen);
}
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {{"projection", projection},
                                        {"odometry", odometry},
                                        {"invalid", invalid},
                                        {"evidence", evidence},
                                        {"detector_threshold", detectorThreshold}};
  return testing_support::runCases(argc, argv, cases);
}
