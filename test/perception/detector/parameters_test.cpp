// The detector's parameters: thresholds that override the model files', and the mirror check.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>
#include <array>
#include <cstdint>
#include <cstdio>

#include "DetectorFixture.h"

using namespace detector_test;

namespace
{
// ---------------------------------------------------------------------------
// Threshold parameters override the ones stored in the model files.
// ---------------------------------------------------------------------------
TEST_CASE(thresholds)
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
// mirrorCheck: from the gate on, the mean with the mirror image's confidence decides.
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

TEST_CASE(mirror_check)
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
} // namespace
