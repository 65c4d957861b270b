#pragma once
// Reader/writer of the engine's model files (format: src/eeball/cnn/MODEL_FORMAT.md).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace eeball::cnn
{
struct RawTensor
{
  std::vector<std::uint32_t> shape;
  std::vector<float> data;
};

struct RawModel
{
  std::string path;
  std::uint32_t version = 0;
  std::uint32_t stage = 0;
  std::map<std::string, float> meta;
  std::map<std::string, RawTensor> tensors;

  /// The tensor `name` with exactly `shape`, else ModelError "<path>: tensor 'name' has shape [..], expected [..]".
  const RawTensor& tensor(const std::string& name, const std::vector<std::uint32_t>& shape) const;
  float metaValue(const std::string& name) const; ///< ModelError if missing
};

constexpr std::uint32_t kModelVersion = 1;

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);
/// Parses a model file; ModelError naming the file for missing/truncated/corrupt content.
RawModel readModelFile(const std::string& path);
RawModel parseModel(const std::string& path, const std::vector<std::uint8_t>& bytes);
/// Serialises (used by tests to make corrupt/mismatched files).
std::vector<std::uint8_t> serializeModel(const RawModel& model);
std::string shapeString(const std::vector<std::uint32_t>& shape);
} // namespace eeball::cnn
