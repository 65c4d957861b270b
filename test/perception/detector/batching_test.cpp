// How the detector does its work: stage 1 in batches, patches cut lazily.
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
/// Stage 1 in batches and lazily cut patches change nothing but the work: the same decisions and percept
/// as one candidate at a time with every patch cut up front; patches behind the search are never cut.
TEST_CASE(batched_and_lazy)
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
} // namespace
