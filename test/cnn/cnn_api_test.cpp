// BallNetwork API: no heap allocation per inference, one shared network + a scratch per thread,
// level selection, misuse errors, and every level agreeing with the scalar reference.
//   cnn_api_test <stage1.eenn> <stage2.eenn>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <thread>
#include <vector>

#include "../common/Check.h"
#include "eeball/cnn/BallNetwork.h"

namespace
{
std::atomic<long> allocations{0};
}
void* operator new(std::size_t n)
{
  ++allocations;
  if(void* p = std::malloc(n ? n : 1))
    return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a)
{
  ++allocations;
  if(void* p = std::aligned_alloc(std::size_t(a), (n + std::size_t(a) - 1) / std::size_t(a) * std::size_t(a)))
    return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

int main(int argc, char** argv)
{
  if(argc != 3)
  {
    std::fprintf(stderr, "usage: %s <stage1> <stage2>\n", argv[0]);
    return 2;
  }
  const auto net = eeball::cnn::BallNetwork::load(argv[1], argv[2]);
  CHECK(net.level() == eeball::cnn::bestAvailableLevel());
  CHECK(eeball::cnn::levelSupported(eeball::cnn::Level::scalar));
  CHECK(std::string(eeball::cnn::levelName(eeball::cnn::Level::sse42)) == "sse42");
  eeball::cnn::Level parsed;
  CHECK(eeball::cnn::levelFromName("avx2", parsed) && parsed == eeball::cnn::Level::avx2);
  CHECK(eeball::cnn::levelFromName("neon", parsed) && parsed == eeball::cnn::Level::neon);
  CHECK(std::string(eeball::cnn::levelName(eeball::cnn::Level::neon)) == "neon");
  CHECK(!eeball::cnn::levelFromName("sse2", parsed));
  // a build has the levels of its target only: x86-64 never neon, AArch64 never sse42 or avx2
#if defined(__aarch64__)
  CHECK(!eeball::cnn::levelCompiled(eeball::cnn::Level::sse42) && !eeball::cnn::levelCompiled(eeball::cnn::Level::avx2));
#else
  CHECK(!eeball::cnn::levelCompiled(eeball::cnn::Level::neon));
#endif
  CHECK(net.exitThreshold() > 0.f && net.exitThreshold() < 1.f);
  CHECK(net.acceptThreshold() > 0.f && net.acceptThreshold() < 1.f);
  CHECK(std::fabs(net.leakyAlpha() - 0.1f) < 1e-6f);

  std::mt19937 rng(5);
  std::vector<std::uint8_t> patches(64 * 3072);
  for(auto& v : patches)
    v = std::uint8_t(rng());

  std::vector<eeball::cnn::Level> levels;
  for(eeball::cnn::Level l : eeball::cnn::kLevels)
    if(eeball::cnn::levelSupported(l))
      levels.push_back(l);
    else
      CHECK(!testing_support::thrownMessage([&] { net.withLevel(l); }).empty());
  std::printf("levels here:");
  for(auto l : levels)
    std::printf(" %s", eeball::cnn::levelName(l));
  std::printf("\n");

  // every level agrees with the scalar reference on random patches
  const auto ref = net.withLevel(eeball::cnn::Level::scalar);
  eeball::cnn::Scratch rs;
  for(auto l : levels)
  {
    const auto n = net.withLevel(l);
    CHECK(n.level() == l);
    eeball::cnn::Scratch s;
    float worst = 0;
    for(int i = 0; i < 64; ++i)
    {
      const std::uint8_t* p = &patches[std::size_t(i) * 3072];
      const eeball::cnn::Result a = n.full(p, s), b = ref.full(p, rs);
      const float e1 = n.stage1(p, s), e2 = ref.stage1(p, rs);
      const eeball::cnn::Result c = n.stage2(s);
      worst = std::max({worst, std::fabs(a.confidence - b.confidence), std::fabs(a.x - b.x), std::fabs(a.y - b.y),
                        std::fabs(e1 - e2), std::fabs(c.x - b.x), std::fabs(c.y - b.y)});
    }
    std::printf("%s vs scalar: max |diff| %.2e\n", eeball::cnn::levelName(l), worst);
    CHECK(worst < 1e-4f);

    // no heap allocation per inference
    eeball::cnn::Result r;
    const long before = allocations.load();
    for(int i = 0; i < 200; ++i)
    {
      const std::uint8_t* p = &patches[std::size_t(i % 64) * 3072];
      n.stage1(p, s);
      r = n.stage2(s);
      n.full(p, s);
      n.detect(p, s, r);
    }
    CHECK(allocations.load() == before);

    // misuse
    eeball::cnn::Scratch fresh;
    CHECK(testing_support::thrownMessage([&] { n.stage2(fresh); }).find("no stage1") != std::string::npos);
    for(auto other : levels)
      if(other != l)
      {
        net.withLevel(other).stage1(patches.data(), fresh);
        CHECK(testing_support::thrownMessage([&] { n.stage2(fresh); }).find("another level") != std::string::npos);
      }
    // features round trip (copyFeatures / setFeatures)
    std::vector<float> f(2048), g(2048);
    n.stage1(patches.data(), s);
    const eeball::cnn::Result direct = n.stage2(s);
    n.copyFeatures(s, f.data());
    eeball::cnn::Scratch t;
    n.setFeatures(f.data(), t);
    n.copyFeatures(t, g.data());
    CHECK(f == g);
    const eeball::cnn::Result viaCopy = n.stage2(t);
    // the SIMD levels keep sep1's pre-activation features: setFeatures stores a preimage of the copied
    // activations, exact up to rounding, so stage 2 agrees to float precision (bit-exact on scalar)
    const float tol = l == eeball::cnn::Level::scalar ? 0.f : 1e-5f;
    CHECK(std::fabs(direct.confidence - viaCopy.confidence) <= tol && std::fabs(direct.x - viaCopy.x) <= 16 * tol &&
          std::fabs(direct.y - viaCopy.y) <= 16 * tol);
    // detect() = stage1 + threshold + stage2
    float e = -1.f;
    const bool passed = n.detect(patches.data(), s, r, &e);
    CHECK(passed == !n.exitRejects(e));
  }

  // one shared network, a scratch per thread: same results as single-threaded
  std::vector<float> expect(64);
  {
    eeball::cnn::Scratch s;
    for(int i = 0; i < 64; ++i)
      expect[i] = net.full(&patches[std::size_t(i) * 3072], s).x;
  }
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for(int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      eeball::cnn::Scratch s;
      for(int rep = 0; rep < 50; ++rep)
        for(int i = 0; i < 64; ++i)
          if(net.full(&patches[std::size_t((i + t) % 64) * 3072], s).x != expect[(i + t) % 64])
            ++mismatches;
    });
  for(auto& th : threads)
    th.join();
  CHECK(mismatches.load() == 0);
  return testing_support::finish("cnn_api_test");
}
