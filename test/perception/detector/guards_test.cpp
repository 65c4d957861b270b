// What the detector refuses to classify or to report: an invalid frame or camera pose, a ball
// above the horizon.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "DetectorFixture.h"

using namespace detector_test;

namespace
{
// ---------------------------------------------------------------------------
// An invalid frame or camera pose: nothing is classified, nothing crashes.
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

TEST_CASE(invalid_frame)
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
// A ball above the horizon cannot lie on the ground.
// ---------------------------------------------------------------------------
TEST_CASE(above_horizon)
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
} // namespace
