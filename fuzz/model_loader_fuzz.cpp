// libFuzzer target: arbitrary bytes as one of the two model files, through the
// whole loader (parsing, shape checks, BatchNorm folding, packing). The first
// input byte picks the stage to replace and whether to repair the CRC, so the
// fuzzer also reaches the structure behind the checksum. Errors must be
// eeball::cnn::ModelError, never crashes or undefined behaviour.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/ModelFile.h"

namespace
{
void writeFile(const std::string& path, const uint8_t* data, size_t size)
{
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}
const std::string kModels = EEBALL_SOURCE_DIR "/config/models/";
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  if(size < 1)
    return 0;
  const bool replaceStage2 = data[0] & 1;
  const bool repairCrc = data[0] & 2;
  std::vector<uint8_t> bytes(data + 1, data + size);
  if(repairCrc && bytes.size() >= 4)
  {
    const uint32_t crc = eeball::cnn::crc32(bytes.data(), bytes.size() - 4);
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);  // little-endian host, little-endian format
  }
  const std::string fuzzPath = "/tmp/eeball_fuzz_model.eenn";
  writeFile(fuzzPath, bytes.data(), bytes.size());
  const std::string s1 = replaceStage2 ? kModels + "ball_stage1.eenn" : fuzzPath;
  const std::string s2 = replaceStage2 ? fuzzPath : kModels + "ball_stage2.eenn";
  try
  {
    eeball::cnn::BallNetwork net = eeball::cnn::BallNetwork::load(s1, s2, eeball::cnn::Level::scalar);
    static uint8_t patch[32 * 32 * 3];
    eeball::cnn::Scratch scratch;
    eeball::cnn::Result r;
    float exitConfidence = 0;
    net.detect(patch, scratch, r, &exitConfidence);
  }
  catch(const eeball::cnn::ModelError&)
  {
  }
  return 0;
}
