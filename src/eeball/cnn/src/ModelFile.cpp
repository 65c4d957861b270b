#include "eeball/cnn/ModelFile.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include "eeball/cnn/BallNetwork.h"

namespace eeball::cnn
{
namespace
{
struct CrcTable
{
  std::uint32_t t[256];
  CrcTable()
  {
    for(std::uint32_t i = 0; i < 256; ++i)
    {
      std::uint32_t c = i;
      for(int k = 0; k < 8; ++k)
        c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
  }
};

class Reader
{
public:
  Reader(const std::string& path, const std::vector<std::uint8_t>& b, std::size_t end) : path_(path), b_(b), end_(end) {}
  template <class T>
  T get(const char* what)
  {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + off_, sizeof(T)); // little-endian host (x86)
    off_ += sizeof(T);
    return v;
  }
  std::string str(const char* what)
  {
    const auto n = get<std::uint16_t>(what);
    need(n, what);
    std::string s(reinterpret_cast<const char*>(b_.data() + off_), n);
    off_ += n;
    return s;
  }
  void floats(float* out, std::size_t n, const std::string& what)
  {
    need(n * 4, what.c_str());
    std::memcpy(out, b_.data() + off_, n * 4);
    off_ += n * 4;
  }
  std::size_t offset() const { return off_; }

private:
  void need(std::size_t n, const char* what)
  {
    if(off_ + n > end_)
      throw ModelError(path_ + ": truncated or malformed file (reading " + what + " at byte " +
                       std::to_string(off_) + ")");
  }
  const std::string& path_;
  const std::vector<std::uint8_t>& b_;
  std::size_t end_, off_ = 0;
};
} // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc)
{
  static const CrcTable table;
  crc = ~crc;
  for(std::size_t i = 0; i < size; ++i)
    crc = table.t[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

std::string shapeString(const std::vector<std::uint32_t>& shape)
{
  std::ostringstream s;
  s << "[";
  for(std::size_t i = 0; i < shape.size(); ++i)
    s << (i ? "," : "") << shape[i];
  s << "]";
  return s.str();
}

const RawTensor& RawModel::tensor(const std::string& name, const std::vector<std::uint32_t>& shape) const
{
  const auto it = tensors.find(name);
  if(it == tensors.end())
    throw ModelError(path + ": tensor '" + name + "' is missing");
  if(it->second.shape != shape)
    throw ModelError(path + ": tensor '" + name + "' has shape " + shapeString(it->second.shape) + ", expected " +
                     shapeString(shape));
  return it->second;
}

float RawModel::metaValue(const std::string& name) const
{
  const auto it = meta.find(name);
  if(it == meta.end())
    throw ModelError(path + ": metadata '" + name + "' is missing");
  return it->second;
}

RawModel parseModel(const std::string& path, const std::vector<std::uint8_t>& bytes)
{
  RawModel m;
  m.path = path;
  if(bytes.empty())
    throw ModelError(path + ": file is empty");
  if(bytes.size() < 24)
    throw ModelError(path + ": truncated file (" + std::to_string(bytes.size()) + " bytes, a header needs 24)");
  if(std::memcmp(bytes.data(), "EENN", 4) != 0)
    throw ModelError(path + ": not an engine model file (bad magic, expected 'EENN')");
  std::uint32_t version;
  std::memcpy(&version, bytes.data() + 4, 4);
  if(version != kModelVersion)
    throw ModelError(path + ": unsupported format version " + std::to_string(version) + " (this engine reads " +
                     std::to_string(kModelVersion) + ")");
  const std::size_t end = bytes.size() - 4;
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + end, 4);
  const std::uint32_t actual = crc32(bytes.data(), end);
  if(stored != actual)
    throw ModelError(path + ": CRC mismatch (file is corrupt or truncated)");
  Reader r(path, bytes, end);
  r.get<std::uint32_t>("magic");
  m.version = r.get<std::uint32_t>("version");
  m.stage = r.get<std::uint32_t>("stage");
  const auto nMeta = r.get<std::uint32_t>("metadata count");
  const auto nTensors = r.get<std::uint32_t>("tensor count");
  if(nMeta > 1000 || nTensors > 1000)
    throw ModelError(path + ": implausible header counts");
  for(std::uint32_t i = 0; i < nMeta; ++i)
  {
    const std::string name = r.str("metadata name");
    m.meta[name] = r.get<float>("metadata value");
  }
  for(std::uint32_t i = 0; i < nTensors; ++i)
  {
    const std::string name = r.str("tensor name");
    RawTensor t;
    const auto nd = r.get<std::uint32_t>("tensor rank");
    if(nd > 8)
      throw ModelError(path + ": tensor '" + name + "' has implausible rank " + std::to_string(nd));
    std::size_t count = 1;
    for(std::uint32_t d = 0; d < nd; ++d)
    {
      t.shape.push_back(r.get<std::uint32_t>("tensor shape"));
      if(t.shape.back() == 0)  // found by fuzz/model_loader_fuzz: an empty tensor has no place in the network
        throw ModelError(path + ": tensor '" + name + "' has a zero dimension");
      count *= t.shape.back();
      if(count > (1u << 24))
        throw ModelError(path + ": tensor '" + name + "' is implausibly large");
    }
    t.data.resize(count);
    r.floats(t.data.data(), count, "tensor '" + name + "' data");
    if(m.tensors.count(name))
      throw ModelError(path + ": tensor '" + name + "' appears twice");
    m.tensors[name] = std::move(t);
  }
  if(r.offset() != end)
    throw ModelError(path + ": " + std::to_string(end - r.offset()) + " unexpected bytes after the last tensor");
  return m;
}

RawModel readModelFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if(!in)
    throw ModelError(path + ": cannot open model file (missing or unreadable)");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parseModel(path, bytes);
}

std::vector<std::uint8_t> serializeModel(const RawModel& model)
{
  std::vector<std::uint8_t> b;
  auto put = [&](const void* p, std::size_t n) {
    const std::size_t at = b.size();
    b.resize(at + n);
    if(n)
      std::memcpy(b.data() + at, p, n);
  };
  auto u32 = [&](std::uint32_t v) { put(&v, 4); };
  auto str = [&](const std::string& s) {
    const auto n = static_cast<std::uint16_t>(s.size());
    put(&n, 2);
    put(s.data(), s.size());
  };
  put("EENN", 4);
  u32(model.version);
  u32(model.stage);
  u32(static_cast<std::uint32_t>(model.meta.size()));
  u32(static_cast<std::uint32_t>(model.tensors.size()));
  for(const auto& [k, v] : model.meta)
  {
    str(k);
    put(&v, 4);
  }
  for(const auto& [k, t] : model.tensors)
  {
    str(k);
    u32(static_cast<std::uint32_t>(t.shape.size()));
    for(auto d : t.shape)
      u32(d);
    put(t.data.data(), t.data.size() * 4);
  }
  u32(crc32(b.data(), b.size()));
  return b;
}
} // namespace eeball::cnn
