// Model loading errors: missing, empty, truncated, corrupt, mismatched, swapped and incomplete
// files give a ModelError that names the file and the problem.
//   cnn_model_file_test <stage1.eenn> <stage2.eenn> <tmpdir>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "../common/Check.h"
#include "eeball/cnn/BallNetwork.h"
#include "eeball/cnn/ModelFile.h"

namespace
{
std::string s1, s2, tmp;

std::vector<std::uint8_t> readAll(const std::string& p)
{
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
std::string write(const std::string& name, const std::vector<std::uint8_t>& b)
{
  const std::string p = tmp + "/" + name;
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  return p;
}
/// Loads (stage1, stage2) and returns the ModelError message ("" if none).
std::string loadError(const std::string& a, const std::string& b)
{
  try
  {
    eeball::cnn::BallNetwork::load(a, b);
  }
  catch(const eeball::cnn::ModelError& e)
  {
    return e.what();
  }
  return "";
}
void expectError(const std::string& msg, const std::string& file, const std::string& phrase)
{
  ++testing_support::checks();
  if(msg.find(file) == std::string::npos || msg.find(phrase) == std::string::npos)
    testing_support::fail(__FILE__, __LINE__,
                          "expected an error naming '" + file + "' with '" + phrase + "', got '" + msg + "'");
  else
    std::printf("ok: %s\n", msg.c_str());
}
} // namespace

int main(int argc, char** argv)
{
  if(argc != 4)
  {
    std::fprintf(stderr, "usage: %s <stage1> <stage2> <tmpdir>\n", argv[0]);
    return 2;
  }
  s1 = argv[1];
  s2 = argv[2];
  tmp = argv[3];
  CHECK(loadError(s1, s2).empty());
  const auto b1 = readAll(s1), b2 = readAll(s2);
  CHECK(b1.size() > 100 && b2.size() > 100);

  // missing
  const std::string missing = tmp + "/does_not_exist.eenn";
  expectError(loadError(missing, s2), missing, "cannot open");
  expectError(loadError(s1, missing), missing, "cannot open");
  // empty
  expectError(loadError(write("empty.eenn", {}), s2), "empty.eenn", "empty");
  // truncated (CRC no longer matches; a very short one fails on the header)
  expectError(loadError(write("trunc.eenn", {b1.begin(), b1.begin() + long(b1.size() / 2)}), s2), "trunc.eenn",
              "CRC mismatch");
  expectError(loadError(s1, write("trunc2.eenn", {b2.begin(), b2.begin() + 10})), "trunc2.eenn", "truncated");
  // corrupt: one flipped bit in the weights
  auto c = b2;
  c[c.size() / 2] ^= 0x10;
  expectError(loadError(s1, write("corrupt.eenn", c)), "corrupt.eenn", "CRC mismatch");
  // bad magic / version
  c = b1;
  c[0] = 'X';
  expectError(loadError(write("magic.eenn", c), s2), "magic.eenn", "bad magic");
  c = b1;
  c[4] = 9;
  expectError(loadError(write("version.eenn", c), s2), "version.eenn", "unsupported format version 9");
  // swapped files
  expectError(loadError(s2, s1), s2, "expected stage 1");

  // structural mismatches: edit the parsed model and re-serialise with a valid CRC
  const eeball::cnn::RawModel m1 = eeball::cnn::parseModel(s1, b1), m2 = eeball::cnn::parseModel(s2, b2);
  {
    auto m = m1;
    m.tensors["sep1/pointwise"].shape = {1, 1, 3, 4};
    m.tensors["sep1/pointwise"].data.resize(12);
    const auto p = write("shape.eenn", eeball::cnn::serializeModel(m));
    expectError(loadError(p, s2), p + ": tensor 'sep1/pointwise' has shape [1,1,3,4], expected [1,1,3,8]", "");
  }
  {
    auto m = m2;
    m.tensors["sep3/depthwise"].shape = {3, 3, 8, 2};
    m.tensors["sep3/depthwise"].data.resize(144);
    const auto p = write("shape2.eenn", eeball::cnn::serializeModel(m));
    expectError(loadError(s1, p), "tensor 'sep3/depthwise' has shape [3,3,8,2], expected [3,3,8,4]", p);
  }
  {
    auto m = m2;
    m.tensors.erase("conv3/bn/moving_variance");
    const auto p = write("missing_tensor.eenn", eeball::cnn::serializeModel(m));
    expectError(loadError(s1, p), p, "tensor 'conv3/bn/moving_variance' is missing");
  }
  {
    auto m = m1;
    m.tensors["extra"] = {{2}, {1.f, 2.f}};
    const auto p = write("extra.eenn", eeball::cnn::serializeModel(m));
    expectError(loadError(p, s2), p, "unexpected tensor 'extra'");
  }
  {
    auto m = m1;
    m.meta.erase("exit_threshold");
    const auto p = write("meta.eenn", eeball::cnn::serializeModel(m));
    expectError(loadError(p, s2), p, "metadata 'exit_threshold' is missing");
  }
  {
    auto m = m2;
    m.meta["leaky_alpha"] = 0.3f;
    const auto p = write("alpha.eenn", eeball::cnn::serializeModel(m));
    expectError(loadError(s1, p), p, "leaky_alpha differs");
  }
  {
    auto m = m2;
    m.tensors["sep2/bn/moving_variance"].data[3] = -1.f;
    const auto p = write("var.eenn", eeball::cnn::serializeModel(m));
    expectError(loadError(s1, p), p, "not positive");
  }
  {
    auto m = m1;
    m.tensors["exit/kernel"].data[7] = std::nanf("");
    const auto p = write("nan.eenn", eeball::cnn::serializeModel(m));
    expectError(loadError(p, s2), p, "non-finite");
  }
  // round trip of the serialiser, and extra bytes before the CRC
  {
    const auto p = write("roundtrip.eenn", eeball::cnn::serializeModel(m1));
    CHECK(loadError(p, s2).empty());
    auto b = eeball::cnn::serializeModel(m1);
    b.insert(b.end() - 4, 3, 0);
    const std::uint32_t crc = eeball::cnn::crc32(b.data(), b.size() - 4);
    std::memcpy(b.data() + b.size() - 4, &crc, 4);
    expectError(loadError(write("trailing.eenn", b), s2), "trailing.eenn", "unexpected bytes");
  }
  // CRC32 check value of "123456789"
  const char* check = "123456789";
  CHECK(eeball::cnn::crc32(reinterpret_cast<const std::uint8_t*>(check), 9) == 0xCBF43926u);
  return testing_support::finish("cnn_model_file_test");
}
