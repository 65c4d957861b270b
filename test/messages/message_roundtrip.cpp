// C++ half of the LCM round trip with Python (test/integration/test_messages.py):
//   message_roundtrip fingerprints          -> "type hash" per line
//   message_roundtrip echo IN_DIR OUT_DIR   -> decodes IN_DIR/<type>.bin, re-encodes to OUT_DIR/<type>.bin
//   message_roundtrip image OUT_FILE        -> writes a known image_t for Python to check field by field
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "spl/ball_candidate_t.hpp"
#include "spl/ball_candidates_t.hpp"
#include "spl/ball_model_t.hpp"
#include "spl/ball_percept_t.hpp"
#include "spl/behaviour_status_t.hpp"
#include "spl/image_t.hpp"
#include "spl/sim_ground_truth_t.hpp"
#include "spl/timing_t.hpp"

namespace
{
template<typename T> void fingerprint(const char* name) { std::printf("%s %lld\n", name, static_cast<long long>(T::getHash())); }

template<typename T> bool echo(const std::string& name, const std::string& in, const std::string& out)
{
  std::ifstream f(in + "/" + name + ".bin", std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  T msg;
  const int used = msg.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
  if(used != static_cast<int>(bytes.size()))
  {
    std::fprintf(stderr, "%s: decode used %d of %zu bytes\n", name.c_str(), used, bytes.size());
    return false;
  }
  std::vector<char> again(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(again.data(), 0, static_cast<int>(again.size()));
  std::ofstream(out + "/" + name + ".bin", std::ios::binary).write(again.data(), static_cast<std::streamsize>(again.size()));
  return true;
}
} // namespace

#define ALL_TYPES(X) X(image_t) X(ball_percept_t) X(ball_candidate_t) X(ball_candidates_t) X(timing_t) \
                     X(ball_model_t) X(behaviour_status_t) X(sim_ground_truth_t)

int main(int argc, char** argv)
{
  const std::string mode = argc > 1 ? argv[1] : "";
  if(mode == "fingerprints")
  {
#define FP(T) fingerprint<spl::T>(#T);
    ALL_TYPES(FP)
    return 0;
  }
  if(mode == "echo" && argc == 4)
  {
    bool ok = true;
#define ECHO(T) ok = echo<spl::T>(#T, argv[2], argv[3]) && ok;
    ALL_TYPES(ECHO)
    return ok ? 0 : 1;
  }
  if(mode == "image" && argc == 3)
  {
    spl::image_t m;
    m.utime = 1700000000123456LL;
    m.frame_id = 4242;
    m.camera = spl::image_t::CAMERA_BOTTOM;
    m.width = 4;
    m.height = 2;
    m.row_stride = 8;
    m.pixel_format = spl::image_t::FORMAT_YUYV;
    m.fx = 281.5; m.fy = 282.25; m.cx = 160.0; m.cy = 120.0;
    for(int i = 0; i < 9; ++i) m.rotation[i] = 0.1 * i;
    m.translation[0] = 0.05; m.translation[1] = -0.01; m.translation[2] = 0.47;
    m.size = 16;
    for(int i = 0; i < 16; ++i) m.data.push_back(static_cast<uint8_t>(i * 16 + 1));
    std::vector<char> bytes(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    std::ofstream(argv[2], std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return 0;
  }
  std::fprintf(stderr, "usage: message_roundtrip fingerprints | echo IN OUT | image FILE\n");
  return 2;
}
