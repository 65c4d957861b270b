// Parity with the Keras test vectors: for one level, every stage's outputs within 1e-4 absolute on
// every exported patch (>= 1,000), every exit and accept decision identical.
//   cnn_parity_test <level> <stage1.eenn> <stage2.eenn> <test_vectors.bin>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <cstdio>
#include <string>
#include <vector>

#include "../common/Check.h"
#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/TestVectors.h"

namespace
{
constexpr double kTol = 1e-4;
double worst = 0;
int reported = 0;
void near(double got, double want, const char* what, int patch, int index = -1)
{
  ++testing_support::checks();
  const double d = std::fabs(got - want);
  worst = std::max(worst, d);
  if(!(d <= kTol))
  {
    ++testing_support::failures();
    if(++reported <= 20)
      std::fprintf(stderr, "FAILED: %s patch %d index %d: engine %.7f keras %.7f (|diff| %.2e > %.0e)\n", what, patch,
                   index, got, want, d, kTol);
  }
}
} // namespace

int main(int argc, char** argv)
{
  if(argc != 5)
  {
    std::fprintf(stderr, "usage: %s <level> <stage1> <stage2> <test_vectors>\n", argv[0]);
    return 2;
  }
  eeball::cnn::Level level;
  if(!eeball::cnn::levelFromName(argv[1], level))
  {
    std::fprintf(stderr, "unknown level %s\n", argv[1]);
    return 2;
  }
  if(!eeball::cnn::levelSupported(level))
  {
    std::printf("level %s not supported here (compiled: %d): skipped\n", argv[1], int(eeball::cnn::levelCompiled(level)));
    return 77;
  }
  const auto net = eeball::cnn::BallNetwork::load(argv[2], argv[3], level);
  const auto tv = eeball::cnn::TestVectors::read(argv[4]);
  CHECK(tv.count >= 1000);
  CHECK(std::fabs(net.exitThreshold() - tv.exitThreshold) < 1e-7);
  CHECK(std::fabs(net.acceptThreshold() - tv.acceptThreshold) < 1e-7);
  eeball::cnn::Scratch scratch, other;
  std::vector<float> feat(2048);
  const int ns = int(tv.sampledIndex.size());
  int exits = 0, accepts = 0, decisionMismatch = 0;
  for(int i = 0; i < tv.count; ++i)
  {
    // stage 1: exit confidence and features
    const float e = net.stage1(tv.patch(i), scratch);
    near(e, tv.exitConfidence[i], "stage1 exit confidence", i);
    net.copyFeatures(scratch, feat.data());
    for(int k = 0; k < ns; ++k)
      near(feat[tv.sampledIndex[k]], tv.sampledFeatures[std::size_t(i) * ns + k], "stage1 features (sampled)", i,
           int(tv.sampledIndex[k]));
    if(i < tv.fullFeatureCount)
      for(int k = 0; k < 2048; ++k)
        near(feat[k], tv.fullFeatures[std::size_t(i) * 2048 + k], "stage1 features (all)", i, k);
    // stage 2 on the engine's own features (no copy)
    const eeball::cnn::Result r2 = net.stage2(scratch);
    const float* k2 = &tv.stage2[std::size_t(i) * 3];
    near(r2.confidence, k2[0], "stage2 confidence", i);
    near(r2.x, k2[1], "stage2 x", i);
    near(r2.y, k2[2], "stage2 y", i);
    // full pass
    const eeball::cnn::Result rf = net.full(tv.patch(i), other);
    const float* kf = &tv.full[std::size_t(i) * 3];
    near(rf.confidence, kf[0], "full confidence", i);
    near(rf.x, kf[1], "full x", i);
    near(rf.y, kf[2], "full y", i);
    // decisions
    const bool kerasExit = tv.exitConfidence[i] < tv.exitThreshold;
    const bool kerasAccept = !kerasExit && k2[0] >= tv.acceptThreshold;
    eeball::cnn::Result rd;
    const bool passed = net.detect(tv.patch(i), scratch, rd);
    const bool accept = passed && net.accepts(rd.confidence);
    exits += !passed;
    accepts += accept;
    if(passed == kerasExit || accept != kerasAccept)
    {
      ++decisionMismatch;
      std::fprintf(stderr, "FAILED: decision patch %d: engine exit %d accept %d, keras exit %d accept %d\n", i,
                   int(!passed), int(accept), int(kerasExit), int(kerasAccept));
    }
    CHECK(net.exitRejects(e) == kerasExit);
  }
  // stage 2 on the Keras features
  for(int i = 0; i < tv.fullFeatureCount; ++i)
  {
    net.setFeatures(&tv.fullFeatures[std::size_t(i) * 2048], scratch);
    const eeball::cnn::Result r = net.stage2(scratch);
    near(r.confidence, tv.stage2[i * 3], "stage2(keras features) confidence", i);
    near(r.x, tv.stage2[i * 3 + 1], "stage2(keras features) x", i);
    near(r.y, tv.stage2[i * 3 + 2], "stage2(keras features) y", i);
  }
  // the batched path (a frame's candidates at once): batches of 1..37 patches over all test patches;
  // every exit confidence and stage-2 result bit-identical to the single-patch path, so within the
  // Keras tolerance and with the same decisions
  {
    eeball::cnn::FeatureBatch batch(37);
    std::vector<const std::uint8_t*> ptrs;
    int bitDiffs = 0, batchPatches = 0;
    for(int start = 0, n = 1; start < tv.count; start += n, n = n % 37 + 1)
    {
      const int m = std::min(n, tv.count - start);
      ptrs.clear();
      for(int k = 0; k < m; ++k)
        ptrs.push_back(tv.patch(start + k));
      net.stage1Batch(ptrs.data(), m, batch, other);
      CHECK(batch.size() == m);
      for(int k = m - 1; k >= 0; --k)  // stage 2 in any order: each patch keeps its own features
      {
        const int i = start + k;
        const float e = net.stage1(tv.patch(i), scratch);
        const eeball::cnn::Result single = net.stage2(scratch);
        const eeball::cnn::Result batched = net.stage2(batch, k, other);
        near(batch.exitConfidence(k), tv.exitConfidence[i], "batched exit confidence", i);
        near(batched.confidence, tv.stage2[std::size_t(i) * 3], "batched stage2 confidence", i);
        bitDiffs += batch.exitConfidence(k) != e || batched.confidence != single.confidence || batched.x != single.x ||
                    batched.y != single.y;
        ++batchPatches;
      }
    }
    CHECK(batchPatches == tv.count);
    CHECK(bitDiffs == 0);
    bool threw = false;
    try
    {
      net.stage1Batch(ptrs.data(), 38, batch, other);
    }
    catch(const std::invalid_argument&)
    {
      threw = true;
    }
    CHECK(threw);
    std::printf("level %s: batched path on %d patches, %d differ from the single-patch path\n", argv[1],
                batchPatches, bitDiffs);
  }
  CHECK(decisionMismatch == 0);
  std::printf("level %s: %d patches, max |diff| %.2e, exits %d (%.1f%%), accepts %d, decision mismatches %d\n",
              argv[1], tv.count, worst, exits, 100.0 * exits / tv.count, accepts, decisionMismatch);
  return testing_support::finish((std::string("cnn_parity_") + argv[1]).c_str());
}
