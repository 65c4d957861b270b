#include "eeball/cnn/BallNetwork.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <string>
#if defined(__aarch64__) && defined(__linux__)
#include <asm/hwcap.h>
#include <sys/auxv.h>
#endif

#include "Layout.h"
#include "Levels.h"
#include "eeball/cnn/ModelFile.h"
#include "eeball/cnn/Reference.h"

namespace eeball::cnn
{
struct PackedWeights : detail::Packed
{
};

// ------------------------------------------------------------------------------------ levels
const char* levelName(Level level)
{
  switch(level)
  {
    case Level::scalar: return "scalar";
    case Level::sse42: return "sse42";
    case Level::avx2: return "avx2";
    case Level::neon: return "neon";
  }
  return "?";
}

bool levelFromName(const std::string& name, Level& level)
{
  for(Level l : kLevels)
    if(name == levelName(l))
    {
      level = l;
      return true;
    }
  return false;
}

bool levelCompiled(Level level)
{
  switch(level)
  {
    case Level::scalar: return true;
    case Level::sse42:
#ifdef EEBALL_CNN_HAVE_SSE42
      return true;
#else
      return false;
#endif
    case Level::avx2:
#ifdef EEBALL_CNN_HAVE_AVX2
      return true;
#else
      return false;
#endif
    case Level::neon:
#ifdef EEBALL_CNN_HAVE_NEON
      return true;
#else
      return false;
#endif
  }
  return false;
}

bool levelSupported(Level level)
{
  if(!levelCompiled(level))
    return false;
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  if(level == Level::sse42)
    return __builtin_cpu_supports("sse4.2");
  if(level == Level::avx2)
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
#if defined(__aarch64__)
  if(level == Level::neon)
  {
    // Advanced SIMD is part of the AArch64 base architecture; the kernel still says whether it runs
#if defined(__linux__) && defined(HWCAP_ASIMD)
    return (getauxval(AT_HWCAP) & HWCAP_ASIMD) != 0;
#else
    return true;
#endif
  }
#endif
  return level == Level::scalar;
}

Level bestAvailableLevel()
{
  for(Level l : {Level::avx2, Level::sse42, Level::neon})
    if(levelSupported(l))
      return l;
  return Level::scalar;
}

namespace
{
const detail::LevelFns* levelFns(Level level)
{
#ifdef EEBALL_CNN_HAVE_AVX2
  if(level == Level::avx2)
    return &detail::kAvx2;
#endif
#ifdef EEBALL_CNN_HAVE_SSE42
  if(level == Level::sse42)
    return &detail::kSse42;
#endif
#ifdef EEBALL_CNN_HAVE_NEON
  if(level == Level::neon)
    return &detail::kNeon;
#endif
  return nullptr;
}

float sigmoid(float x) { return 1.f / (1.f + std::exp(-x)); }

// ------------------------------------------------------------------------------------ folding
using Shape = std::vector<std::uint32_t>;

void checkFinite(const RawModel& m, const std::string& name, const std::vector<float>& v)
{
  for(float x : v)
    if(!std::isfinite(x))
      throw ModelError(m.path + ": tensor '" + name + "' contains a non-finite value");
}

const std::vector<float>& get(const RawModel& m, const std::string& name, const Shape& shape)
{
  const auto& t = m.tensor(name, shape);
  checkFinite(m, name, t.data);
  return t.data;
}

/// Folds BN into a [cin][cout] kernel (stored [1,1,cin,cout]); returns kernel and bias.
void foldBn(const RawModel& m, const std::string& block, const std::vector<float>& kernel, int cin, int cout,
            std::vector<float>& w, std::vector<float>& b)
{
  const Shape c{std::uint32_t(cout)};
  const auto& gamma = get(m, block + "/bn/gamma", c);
  const auto& beta = get(m, block + "/bn/beta", c);
  const auto& mean = get(m, block + "/bn/moving_mean", c);
  const auto& var = get(m, block + "/bn/moving_variance", c);
  const float eps = m.metaValue(block + "/bn/epsilon");
  w.assign(std::size_t(cin) * cout, 0.f);
  b.assign(cout, 0.f);
  for(int o = 0; o < cout; ++o)
  {
    if(!(var[o] + eps > 0.f))
      throw ModelError(m.path + ": tensor '" + block + "/bn/moving_variance' + epsilon is not positive");
    const double s = double(gamma[o]) / std::sqrt(double(var[o]) + double(eps));
    for(int i = 0; i < cin; ++i)
      w[i * cout + o] = float(kernel[i * cout + o] * s);
    b[o] = float(double(beta[o]) - double(mean[o]) * s);
  }
}

void foldSep(const RawModel& m, const std::string& name, int cin, int dm, int cout, std::vector<float>& dw,
             std::vector<float>& pw, std::vector<float>& b)
{
  dw = get(m, name + "/depthwise", {3, 3, std::uint32_t(cin), std::uint32_t(dm)});
  const auto& p = get(m, name + "/pointwise", {1, 1, std::uint32_t(cin * dm), std::uint32_t(cout)});
  foldBn(m, name, p, cin * dm, cout, pw, b);
}

void foldConv(const RawModel& m, const std::string& name, int cin, int cout, std::vector<float>& w,
              std::vector<float>& b)
{
  const auto& k = get(m, name + "/kernel", {1, 1, std::uint32_t(cin), std::uint32_t(cout)});
  foldBn(m, name, k, cin, cout, w, b);
}

void checkTensors(const RawModel& m, const std::vector<std::string>& expected)
{
  for(const auto& [name, t] : m.tensors)
  {
    bool known = false;
    for(const auto& e : expected)
      known = known || name == e;
    if(!known)
      throw ModelError(m.path + ": unexpected tensor '" + name + "' (not part of the stage-" +
                       std::to_string(m.stage) + " architecture)");
  }
}

std::vector<std::string> blockTensors(const std::string& n, bool sep)
{
  std::vector<std::string> v;
  if(sep)
    v = {n + "/depthwise", n + "/pointwise"};
  else
    v = {n + "/kernel"};
  for(const char* s : {"gamma", "beta", "moving_mean", "moving_variance"})
    v.push_back(n + "/bn/" + s);
  return v;
}

FoldedWeights fold(const RawModel& s1, const RawModel& s2)
{
  FoldedWeights f;
  if(s1.stage != 1)
    throw ModelError(s1.path + ": is a stage-" + std::to_string(s1.stage) + " file, expected stage 1");
  if(s2.stage != 2)
    throw ModelError(s2.path + ": is a stage-" + std::to_string(s2.stage) + " file, expected stage 2");
  auto e1 = blockTensors("sep1", true);
  e1.insert(e1.end(), {"exit/kernel", "exit/bias"});
  checkTensors(s1, e1);
  std::vector<std::string> e2;
  for(auto [n, sep] : {std::pair{"conv1", false}, {"sep2", true}, {"conv2", false}, {"sep3", true}, {"conv3", false},
                       {"sep4", true}, {"conv4", false}})
  {
    const auto t = blockTensors(n, sep);
    e2.insert(e2.end(), t.begin(), t.end());
  }
  e2.insert(e2.end(), {"dense/kernel", "dense/bias"});
  checkTensors(s2, e2);

  f.alpha = s1.metaValue("leaky_alpha");
  if(!(f.alpha >= 0.f && f.alpha <= 1.f))
    throw ModelError(s1.path + ": leaky_alpha " + std::to_string(f.alpha) + " outside [0,1]");
  if(s2.metaValue("leaky_alpha") != f.alpha)
    throw ModelError(s2.path + ": leaky_alpha differs from " + s1.path + " (files from different exports?)");
  const float scale = s1.metaValue("input_scale");
  if(!(scale > 0.f && std::isfinite(scale)))
    throw ModelError(s1.path + ": input_scale must be positive");
  f.exitThreshold = s1.metaValue("exit_threshold");
  f.acceptThreshold = s2.metaValue("accept_threshold");

  foldSep(s1, "sep1", 3, 1, 8, f.s1dw, f.s1pw, f.s1b);
  for(float& w : f.s1dw)
    w *= scale;
  f.ew = get(s1, "exit/kernel", {512, 1});
  f.eb = get(s1, "exit/bias", {1})[0];
  foldConv(s2, "conv1", 8, 4, f.c1w, f.c1b);
  foldSep(s2, "sep2", 4, 2, 16, f.s2dw, f.s2pw, f.s2b);
  foldConv(s2, "conv2", 16, 8, f.c2w, f.c2b);
  foldSep(s2, "sep3", 8, 4, 20, f.s3dw, f.s3pw, f.s3b);
  foldConv(s2, "conv3", 20, 12, f.c3w, f.c3b);
  foldSep(s2, "sep4", 12, 8, 32, f.s4dw, f.s4pw, f.s4b);
  foldConv(s2, "conv4", 32, 16, f.c4w, f.c4b);
  f.dw = get(s2, "dense/kernel", {64, 3});
  f.db = get(s2, "dense/bias", {3});
  return f;
}

// ------------------------------------------------------------------------------------ packing
/// dw (Keras [9][C][DM]) -> engine [9][C*DM] order (q*DM+m)*4+l; pw rows permuted alike, cols padded to ws.
void packSep(const std::vector<float>& dwK, const std::vector<float>& pwK, const std::vector<float>& bK, int c,
             int dm, int cout, float* dw, float* pw, int ws, float* b)
{
  const int nd = c * dm;
  for(int q = 0; q < c / 4; ++q)
    for(int m = 0; m < dm; ++m)
      for(int l = 0; l < 4; ++l)
      {
        const int d = (q * dm + m) * 4 + l, ch = 4 * q + l, k = ch * dm + m;
        for(int tap = 0; tap < 9; ++tap)
          dw[tap * nd + d] = dwK[(tap * c + ch) * dm + m];
        for(int o = 0; o < cout; ++o)
          pw[d * ws + o] = pwK[k * cout + o];
      }
  for(int o = 0; o < cout; ++o)
    b[o] = bK[o];
}

void packConv(const std::vector<float>& wK, const std::vector<float>& bK, int cin, int cout, float* w, int ws,
              float* b)
{
  for(int i = 0; i < cin; ++i)
    for(int o = 0; o < cout; ++o)
      w[i * ws + o] = wK[i * cout + o];
  for(int o = 0; o < cout; ++o)
    b[o] = bK[o];
}

std::shared_ptr<PackedWeights> pack(const FoldedWeights& f)
{
  auto p = std::make_shared<PackedWeights>();
  std::memset(static_cast<detail::Packed*>(p.get()), 0, sizeof(detail::Packed));
  p->alpha = f.alpha;
  p->exitBias = f.eb;
  for(int tap = 0; tap < 9; ++tap)
    for(int ch = 0; ch < 3; ++ch)
      p->l1dw[ch][tap] = f.s1dw[tap * 3 + ch];
  for(int l = 0; l < 8; ++l)
  {
    for(int c = 0; c < 3; ++c)
      for(int o = 0; o < 8; ++o)
        p->l1pwB[c * 8 + o][l] = f.s1pw[c * 8 + o];
    for(int o = 0; o < 8; ++o)
      p->l1pwB[24 + o][l] = f.s1b[o];
    for(int i = 0; i < 32; ++i)
      p->c1wB[i][l] = f.c1w[i];
    for(int k = 0; k < 4; ++k)
      p->c1wB[32 + k][l] = f.c1b[k];
  }
  packSep(f.s2dw, f.s2pw, f.s2b, 4, 2, 16, &p->s2dw[0][0], &p->s2pw[0][0], 16, p->s2b);
  packConv(f.c2w, f.c2b, 16, 8, &p->c2w[0][0], 8, p->c2b);
  packSep(f.s3dw, f.s3pw, f.s3b, 8, 4, 20, &p->s3dw[0][0], &p->s3pw[0][0], 24, p->s3b);
  packConv(f.c3w, f.c3b, 20, 12, &p->c3w[0][0], 16, p->c3b);
  // the last 4 outputs of sep3 (20) and conv3 (12) by input-channel pair (kernels::pointwiseHalfTail)
  for(int o = 0; o < 4; ++o)
  {
    for(int l = 0; l < 2; ++l)
    {
      for(int i = 0; i < 16; ++i)
        p->s3pwT[i][2 * o + l] = p->s3pw[2 * i + l][16 + o];
      for(int i = 0; i < 10; ++i)
        p->c3wT[i][2 * o + l] = p->c3w[2 * i + l][8 + o];
    }
    p->s3bT[2 * o] = p->s3b[16 + o];
    p->c3bT[2 * o] = p->c3b[8 + o];
  }
  packSep(f.s4dw, f.s4pw, f.s4b, 12, 8, 32, &p->s4dw[0][0], &p->s4pw[0][0], 32, p->s4b);
  packConv(f.c4w, f.c4b, 32, 16, &p->c4w[0][0], 16, p->c4b);
  packConv(f.dw, f.db, 64, 3, &p->dw[0][0], 4, p->db);
  // planar exit weights (see exitLogitPlanar)
  for(int y = 0; y < 8; ++y)
    for(int xb = 0; xb < 2; ++xb)
      for(int c = 0; c < 8; ++c)
        for(int l = 0; l < 4; ++l)
          p->ew8[((y * 2 + xb) * 4 + c / 2) * 8 + (c % 2) * 4 + l] = f.ew[(y * 8 + xb * 4 + l) * 8 + c];
  for(int y = 0; y < 8; ++y)
    for(int xb = 0; xb < 4; ++xb)
      for(int c = 0; c < 8; ++c)
        for(int l = 0; l < 2; ++l)
          p->ew4[((y * 4 + xb) * 4 + c / 2) * 4 + (c % 2) * 2 + l] = f.ew[(y * 8 + xb * 2 + l) * 8 + c];
  return p;
}
} // namespace

// ------------------------------------------------------------------------------------ Scratch
Scratch::Scratch() : buffers_(new detail::Buffers()) {}
Scratch::~Scratch() { delete buffers_; }
Scratch::Scratch(Scratch&& o) noexcept : featuresLevel(o.featuresLevel), buffers_(o.buffers_) { o.buffers_ = nullptr; }
Scratch& Scratch::operator=(Scratch&& o) noexcept
{
  std::swap(buffers_, o.buffers_);
  featuresLevel = o.featuresLevel;
  return *this;
}

// ------------------------------------------------------------------------------------ FeatureBatch
static_assert(FeatureBatch::kFloatsPerPatch == detail::kFeatureFloats, "FeatureBatch: feature size");

FeatureBatch::FeatureBatch(int capacity) : capacity_(std::max(0, capacity))
{
  const std::size_t n = std::size_t(capacity_) * kFloatsPerPatch;
  features_ = static_cast<float*>(::operator new[](std::max<std::size_t>(1, n) * sizeof(float), std::align_val_t(64)));
  exit_ = new float[std::max(1, capacity_)]();
}
FeatureBatch::~FeatureBatch()
{
  ::operator delete[](features_, std::align_val_t(64));
  delete[] exit_;
}
FeatureBatch::FeatureBatch(FeatureBatch&& o) noexcept
    : features_(o.features_), exit_(o.exit_), capacity_(o.capacity_), size_(o.size_), level_(o.level_)
{
  o.features_ = nullptr;
  o.exit_ = nullptr;
  o.capacity_ = o.size_ = 0;
  o.level_ = -1;
}
FeatureBatch& FeatureBatch::operator=(FeatureBatch&& o) noexcept
{
  std::swap(features_, o.features_);
  std::swap(exit_, o.exit_);
  std::swap(capacity_, o.capacity_);
  std::swap(size_, o.size_);
  std::swap(level_, o.level_);
  return *this;
}

// ------------------------------------------------------------------------------------ BallNetwork
BallNetwork BallNetwork::load(const std::string& stage1Path, const std::string& stage2Path, Level level)
{
  const RawModel s1 = readModelFile(stage1Path);
  const RawModel s2 = readModelFile(stage2Path);
  BallNetwork net;
  auto folded = std::make_shared<FoldedWeights>(fold(s1, s2));
  net.packed_ = pack(*folded);
  net.folded_ = std::move(folded);
  return net.withLevel(level);
}

BallNetwork::BallNetwork(BallNetwork&&) noexcept = default;
BallNetwork& BallNetwork::operator=(BallNetwork&&) noexcept = default;
BallNetwork::~BallNetwork() = default;

BallNetwork BallNetwork::withLevel(Level level) const
{
  if(!levelSupported(level))
    throw std::invalid_argument(std::string("cnn: level ") + levelName(level) +
                                (levelCompiled(level) ? " is not supported by this CPU" : " is not compiled in"));
  BallNetwork n;
  n.folded_ = folded_;
  n.packed_ = packed_;
  n.level_ = level;
  return n;
}

float BallNetwork::stage1(const std::uint8_t* patch, Scratch& scratch) const
{
  detail::Buffers& b = scratch.buffers();
  scratch.featuresLevel = int(level_);
  if(const auto* fns = levelFns(level_))
  {
    return sigmoid(fns->stage1(*packed_, patch, b));
  }
  return ref::stage1(*folded_, patch, b.fRef);
}

Result BallNetwork::stage2(Scratch& scratch) const
{
  if(scratch.featuresLevel != int(level_))
    throw std::logic_error(scratch.featuresLevel < 0
                               ? "eeball::cnn::BallNetwork::stage2: no stage1() features in this scratch"
                               : "eeball::cnn::BallNetwork::stage2: the features in this scratch come from another level");
  detail::Buffers& b = scratch.buffers();
  if(const auto* fns = levelFns(level_))
    fns->stage2(*packed_, b, b.out);
  else
    ref::stage2(*folded_, b.fRef, b.out);
  if(levelFns(level_))
    b.out[0] = sigmoid(b.out[0]);
  return {b.out[0], b.out[1], b.out[2]};
}

Result BallNetwork::full(const std::uint8_t* patch, Scratch& scratch) const
{
  detail::Buffers& b = scratch.buffers();
  scratch.featuresLevel = int(level_);
  if(const auto* fns = levelFns(level_))
  {
    fns->features(*packed_, patch, b);
    fns->stage2(*packed_, b, b.out);
    return {sigmoid(b.out[0]), b.out[1], b.out[2]};
  }
  ref::full(*folded_, patch, b.fRef, b.out);
  return {b.out[0], b.out[1], b.out[2]};
}

void BallNetwork::stage1Batch(const std::uint8_t* const* patches, int n, FeatureBatch& batch, Scratch& scratch) const
{
  if(n < 0 || n > batch.capacity_)
    throw std::invalid_argument("eeball::cnn::BallNetwork::stage1Batch: " + std::to_string(n) +
                                " patches for a batch of capacity " + std::to_string(batch.capacity_));
  batch.size_ = n;
  batch.level_ = int(level_);
  if(const auto* fns = levelFns(level_))
  {
    fns->stage1Batch(*packed_, patches, n, scratch.buffers(), batch.features_, batch.exit_);
    for(int i = 0; i < n; ++i)
      batch.exit_[i] = sigmoid(batch.exit_[i]);
    return;
  }
  for(int i = 0; i < n; ++i)
    batch.exit_[i] = ref::stage1(*folded_, patches[i], batch.features_ + std::size_t(i) * FeatureBatch::kFloatsPerPatch);
}

Result BallNetwork::stage2(const FeatureBatch& batch, int i, Scratch& scratch) const
{
  if(batch.level_ != int(level_))
    throw std::logic_error(batch.level_ < 0 ? "eeball::cnn::BallNetwork::stage2: no stage1Batch() in this batch"
                                            : "eeball::cnn::BallNetwork::stage2: the batch comes from another level");
  if(i < 0 || i >= batch.size_)
    throw std::out_of_range("eeball::cnn::BallNetwork::stage2: patch " + std::to_string(i) + " of a batch of " +
                            std::to_string(batch.size_));
  detail::Buffers& b = scratch.buffers();
  if(const auto* fns = levelFns(level_))
  {
    fns->stage2From(*packed_, batch.features(i), b, b.out);
    return {sigmoid(b.out[0]), b.out[1], b.out[2]};
  }
  ref::stage2(*folded_, batch.features(i), b.out);
  return {b.out[0], b.out[1], b.out[2]};
}

bool BallNetwork::detect(const std::uint8_t* patch, Scratch& scratch, Result& result, float* exitConfidence) const
{
  const float e = stage1(patch, scratch);
  if(exitConfidence)
    *exitConfidence = e;
  if(exitRejects(e))
    return false;
  result = stage2(scratch);
  return true;
}

float BallNetwork::exitThreshold() const { return folded_->exitThreshold; }
float BallNetwork::acceptThreshold() const { return folded_->acceptThreshold; }
float BallNetwork::leakyAlpha() const { return folded_->alpha; }
const FoldedWeights& BallNetwork::folded() const { return *folded_; }

namespace
{
int vectorWidth(int level) { return level == int(Level::avx2) ? 8 : 4; }
} // namespace

void BallNetwork::copyFeatures(const Scratch& scratch, float* nhwc) const
{
  const detail::Buffers& b = scratch.buffers();
  if(scratch.featuresLevel == int(Level::scalar))
  {
    std::memcpy(nhwc, b.fRef, sizeof(b.fRef));
    return;
  }
  const int w = vectorWidth(scratch.featuresLevel);
  for(int y = 0; y < 16; ++y)
    for(int x = 0; x < 16; ++x)
      for(int c = 0; c < 8; ++c)
      {
        const float v = b.f[detail::featureOffset(w, y, x, c)]; // pre-activation (Layout.h)
        nhwc[(y * 16 + x) * 8 + c] = std::max(v, v * folded_->alpha);
      }
}

void BallNetwork::setFeatures(const float* nhwc, Scratch& scratch) const
{
  detail::Buffers& b = scratch.buffers();
  scratch.featuresLevel = int(level_);
  if(level_ == Level::scalar)
  {
    std::memcpy(b.fRef, nhwc, sizeof(b.fRef));
    return;
  }
  // the SIMD levels keep the features before sep1's LeakyReLU: store a preimage (exact up to rounding;
  // with alpha = 0 the features are >= 0 and their own preimage)
  const int w = vectorWidth(int(level_));
  const float alpha = folded_->alpha;
  for(int y = 0; y < 16; ++y)
    for(int x = 0; x < 16; ++x)
      for(int c = 0; c < 8; ++c)
      {
        const float v = nhwc[(y * 16 + x) * 8 + c];
        b.f[detail::featureOffset(w, y, x, c)] = v < 0.f && alpha > 0.f ? v / alpha : v;
      }
}
} // namespace eeball::cnn
