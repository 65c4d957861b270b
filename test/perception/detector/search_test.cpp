// The search over a frame's candidates: the first accept ends it, the full CNN without the early
// exit gives the same answer, all rejected, no candidates.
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
// The first accept ends the frame.
// ---------------------------------------------------------------------------
TEST_CASE(first_accept_ends_frame)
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
// useEarlyExit = false: the full CNN on every candidate, same answer.
// ---------------------------------------------------------------------------
TEST_CASE(no_early_exit)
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
// Nothing accepted, nothing to look at.
// ---------------------------------------------------------------------------
TEST_CASE(all_rejected)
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

TEST_CASE(no_candidates)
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
} // namespace
