#include "DetectorFixture.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <utility>

namespace detector_test
{
const std::string kModels = std::string(EEBALL_SOURCE_DIR) + "/config/models/";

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
    if(!p->ok)
      throw std::runtime_error("too few patches of some class in test_vectors.bin");
    return p;
  }();
  return *d;
}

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

bool networkBallBelowHorizon(const Frame& f, int i, const eeball::cnn::Result& r)
{
  const Eigen::Vector2f p = imagePosition(f.patches.patches[i], r);
  return camera(f).imageToPlane(p.x(), p.y(), kBallRadius).has_value();
}

Frame mainFrame()
{
  const Data& d = data();
  Frame f;
  f.addRow({d.exitRejected[0], d.stage2Rejected[0], d.accepted[0], d.accepted[1]});
  return f;
}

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
} // namespace detector_test
