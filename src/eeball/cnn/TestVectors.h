#pragma once
// Keras test vectors written by eeball-export (config/models/test_vectors.bin):
// patches and the Keras outputs of every stage, for the parity tests and the benchmark.
#include <cstdint>
#include <string>
#include <vector>

namespace eeball::cnn
{
struct TestVectors
{
  int count = 0;                      ///< patches
  int fullFeatureCount = 0;           ///< patches whose complete 16x16x8 features are stored
  float exitThreshold = 0.f, acceptThreshold = 0.f;
  std::vector<std::uint32_t> sampledIndex;  ///< feature indices (NHWC flat) stored for every patch
  std::vector<std::uint8_t> patches;        ///< [count][32][32][3]
  std::vector<float> exitConfidence;        ///< [count]      Keras stage 1 exit output
  std::vector<float> stage2;                ///< [count][3]   Keras stage 2 on Keras features
  std::vector<float> full;                  ///< [count][3]   Keras full CNN
  std::vector<float> sampledFeatures;       ///< [count][sampledIndex.size()]
  std::vector<float> fullFeatures;          ///< [fullFeatureCount][2048]

  const std::uint8_t* patch(int i) const { return patches.data() + std::size_t(i) * 3072; }
  /// Throws eeball::cnn::ModelError naming the file for a missing/truncated/corrupt file.
  static TestVectors read(const std::string& path);
};
} // namespace eeball::cnn
