#pragma once
// Early-exit ball CNN inference engine (the paper's network, see docs/cnn.md).
//
//   auto net = eeball::cnn::BallNetwork::load("config/models/ball_stage1.eenn",
//                                     "config/models/ball_stage2.eenn");   // throws eeball::cnn::ModelError
//   eeball::cnn::Scratch scratch;                       // one per caller/thread, reused
//   float exitConf = net.stage1(patch, scratch); // patch: 32x32 RGB uint8, HWC row-major
//   if(!net.exitRejects(exitConf)) {
//     eeball::cnn::Result r = net.stage2(scratch);     // uses the features stage1 left in scratch
//     if(net.accepts(r.confidence)) ...         // r.x, r.y: ball centre in patch pixels
//   }
//
// A frame's candidates at once (stage 1 of all, then stage 2 in order until the first ball):
//   eeball::cnn::FeatureBatch batch(64);                // capacity in patches, allocated once
//   net.stage1Batch(patchPointers, n, batch, scratch);  // batch.exitConfidence(i), features of each kept
//   for(int i = 0; i < n; ++i)
//     if(!net.exitRejects(batch.exitConfidence(i)) && net.accepts(net.stage2(batch, i, scratch).confidence)) break;
// The batched path runs the very instructions of stage1/stage2 on each patch: same results, bit for bit.
//
// A loaded BallNetwork is immutable: share it between threads, give each its own Scratch.
// No heap allocation happens in stage1/stage2/full/stage1Batch.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace eeball::cnn
{
/// A missing, truncated, corrupt or mismatched model file; what() names the file and the problem.
class ModelError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Implementation levels. Scalar is the plain reference every SIMD kernel is tested against; sse42 and
/// avx2 are the x86 levels, neon the AArch64 one (a build compiles those of its target, EEBALL_CNN_MAX_LEVEL).
enum class Level
{
  scalar = 0,
  sse42 = 1,
  avx2 = 2,
  neon = 3,
};
/// every level, in the order of the enum
inline constexpr Level kLevels[] = {Level::scalar, Level::sse42, Level::avx2, Level::neon};

const char* levelName(Level level);                 ///< "scalar", "sse42", "avx2", "neon"
bool levelFromName(const std::string& name, Level& level);
bool levelCompiled(Level level);                    ///< built into this binary (CMake EEBALL_CNN_MAX_LEVEL)
bool levelSupported(Level level);                   ///< compiled and the CPU can run it
Level bestAvailableLevel();                         ///< highest supported level

struct Result
{
  float confidence = 0.f; ///< sigmoid of the ball logit, 0..1
  float x = 0.f;          ///< ball centre in patch pixel coordinates (0..32, pixel centres at +0.5)
  float y = 0.f;
};

struct PackedWeights;
struct FoldedWeights;
namespace detail
{
struct Buffers;
}

/// Per-caller working memory (aligned, allocated once). Holds the stage-1 features between
/// stage1() and stage2(). Not shareable between concurrent callers.
class Scratch
{
public:
  Scratch();
  ~Scratch();
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  Scratch(Scratch&&) noexcept;
  Scratch& operator=(Scratch&&) noexcept;

  detail::Buffers& buffers() const { return *buffers_; } ///< internal layouts (src/Layout.h)
  int featuresLevel = -1; ///< level whose stage1 filled the features, -1: none

private:
  detail::Buffers* buffers_ = nullptr;
};

/// Stage-1 features and exit confidences of up to capacity() patches (one stage1Batch call), kept for
/// stage2(batch, i, ...). Aligned, allocated once; not shareable between concurrent callers.
class FeatureBatch
{
public:
  explicit FeatureBatch(int capacity = 64);
  ~FeatureBatch();
  FeatureBatch(const FeatureBatch&) = delete;
  FeatureBatch& operator=(const FeatureBatch&) = delete;
  FeatureBatch(FeatureBatch&&) noexcept;
  FeatureBatch& operator=(FeatureBatch&&) noexcept;

  int capacity() const { return capacity_; }
  int size() const { return size_; }                        ///< patches of the last stage1Batch
  float exitConfidence(int i) const { return exit_[i]; }    ///< 0 <= i < size()
  const float* features(int i) const { return features_ + std::size_t(i) * kFloatsPerPatch; } ///< internal layout

  static constexpr int kFloatsPerPatch = 16 * 16 * 8;

private:
  friend class BallNetwork;
  float* features_ = nullptr;
  float* exit_ = nullptr;
  int capacity_ = 0;
  int size_ = 0;
  int level_ = -1;  ///< level whose stage1Batch filled it
};

class BallNetwork
{
public:
  /// Loads both stage files; BatchNorm and the input scale are folded here.
  /// Throws ModelError naming the file and the problem.
  static BallNetwork load(const std::string& stage1Path, const std::string& stage2Path,
                          Level level = bestAvailableLevel());

  BallNetwork(BallNetwork&&) noexcept;
  BallNetwork& operator=(BallNetwork&&) noexcept;
  ~BallNetwork();

  /// Patch -> 16x16x8 features (kept in scratch) and the early-exit confidence.
  float stage1(const std::uint8_t* patch32x32rgb, Scratch& scratch) const;
  /// Features of the last stage1() on this scratch -> {confidence, x, y}. No copy of the features.
  Result stage2(Scratch& scratch) const;
  /// The full CNN in one pass (no exit head), for comparison.
  Result full(const std::uint8_t* patch32x32rgb, Scratch& scratch) const;
  /// Stage 1 of n patches (n <= batch.capacity(), else std::invalid_argument): their exit confidences
  /// (batch.exitConfidence(i)) and features, kept in the batch for stage2(batch, i, scratch).
  void stage1Batch(const std::uint8_t* const* patches32x32rgb, int n, FeatureBatch& batch, Scratch& scratch) const;
  /// Stage 2 on the features of patch i of the last stage1Batch (scratch: working memory only).
  Result stage2(const FeatureBatch& batch, int i, Scratch& scratch) const;
  /// Early-exit pipeline: stage1, and stage2 only when the exit does not reject.
  /// Returns false when rejected early (result untouched); exitConfidence is always set.
  bool detect(const std::uint8_t* patch32x32rgb, Scratch& scratch, Result& result,
              float* exitConfidence = nullptr) const;

  float exitThreshold() const;   ///< stage 1 rejects when exit confidence < this
  float acceptThreshold() const; ///< a ball when stage-2 confidence >= this
  float leakyAlpha() const;
  bool exitRejects(float exitConfidence) const { return exitConfidence < exitThreshold(); }
  bool accepts(float confidence) const { return confidence >= acceptThreshold(); }

  Level level() const { return level_; }
  /// Same weights, another level (throws std::invalid_argument if the level is not supported).
  BallNetwork withLevel(Level level) const;

  // --- for tests and tools (these copy) ---
  /// Copies the features of the last stage1() on this scratch as NHWC [16][16][8].
  void copyFeatures(const Scratch& scratch, float* nhwc16x16x8) const;
  /// Loads NHWC [16][16][8] features into the scratch (as if stage1 had produced them).
  void setFeatures(const float* nhwc16x16x8, Scratch& scratch) const;
  const FoldedWeights& folded() const;

private:
  BallNetwork() = default;
  std::shared_ptr<const FoldedWeights> folded_;
  std::shared_ptr<const PackedWeights> packed_;
  Level level_ = Level::scalar;
};
} // namespace eeball::cnn
