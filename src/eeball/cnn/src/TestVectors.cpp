#include "eeball/cnn/TestVectors.h"

#include <cstring>
#include <fstream>

#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/ModelFile.h"

namespace eeball::cnn
{
TestVectors TestVectors::read(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if(!in)
    throw ModelError(path + ": cannot open test vectors (missing or unreadable)");
  std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if(b.size() < 36 || std::memcmp(b.data(), "EETV", 4) != 0)
    throw ModelError(path + ": not a test vector file (bad magic or too short)");
  std::uint32_t crc;
  std::memcpy(&crc, b.data() + b.size() - 4, 4);
  if(crc != crc32(b.data(), b.size() - 4))
    throw ModelError(path + ": CRC mismatch (corrupt or truncated)");
  std::size_t off = 4;
  auto take = [&](void* dst, std::size_t n) {
    if(off + n > b.size() - 4)
      throw ModelError(path + ": truncated test vectors");
    std::memcpy(dst, b.data() + off, n);
    off += n;
  };
  std::uint32_t h[4];
  take(h, 16);
  if(h[0] != 1)
    throw ModelError(path + ": unsupported test vector version " + std::to_string(h[0]));
  TestVectors t;
  t.count = int(h[1]);
  t.fullFeatureCount = int(h[2]);
  const std::size_t ns = h[3];
  take(&t.exitThreshold, 4);
  take(&t.acceptThreshold, 4);
  t.sampledIndex.resize(ns);
  take(t.sampledIndex.data(), ns * 4);
  const std::size_t n = std::size_t(t.count);
  t.patches.resize(n * 3072);
  take(t.patches.data(), t.patches.size());
  t.exitConfidence.resize(n);
  take(t.exitConfidence.data(), n * 4);
  t.stage2.resize(n * 3);
  take(t.stage2.data(), n * 12);
  t.full.resize(n * 3);
  take(t.full.data(), n * 12);
  t.sampledFeatures.resize(n * ns);
  take(t.sampledFeatures.data(), n * ns * 4);
  t.fullFeatures.resize(std::size_t(t.fullFeatureCount) * 2048);
  take(t.fullFeatures.data(), t.fullFeatures.size() * 4);
  if(off != b.size() - 4)
    throw ModelError(path + ": unexpected trailing bytes in test vectors");
  return t;
}
} // namespace eeball::cnn
