// ImageReceiver: decoding without trusting length fields, every pixel format,
// strides, pose/intrinsics checks and the frame-id rules; colour conversions.
#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <unistd.h>
#include <vector>

#include "../common/Check.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ImageStatus.h"
#include "eeball/representations/IncomingImage.h"
#include "spl/image_t.hpp"

namespace
{
struct Receiver
{
  eeball::framework::ModuleManager mm;
  Receiver() : mm(config(), {"IncomingImage"}) {}
  static std::string config()
  {
    // One file per process: ctest runs the cases of this binary in parallel.
    const std::string path = std::string(TEST_TMP_DIR) + "/receiver_" + std::to_string(getpid()) + ".toml";
    std::ofstream(path) << "[providers]\nImageStatus = \"ImageReceiver\"\nImage = \"ImageReceiver\"\n"
                           "CameraInfo = \"ImageReceiver\"\nCameraMatrix = \"ImageReceiver\"\n";
    return path;
  }
  const ImageStatus& feed(const std::vector<uint8_t>& bytes, CameraId channel = CameraId::top)
  {
    mm.blackboard().get<IncomingImage>("IncomingImage") = IncomingImage{bytes.data(), bytes.size(), channel, 0};
    mm.runFrame();
    return mm.blackboard().get<ImageStatus>("ImageStatus");
  }
  /// Encodes and feeds a message; its bytes are kept until the next one, as the process keeps a message for
  /// its frame (a YUYV image points into them).
  const ImageStatus& feed(const spl::image_t& m, CameraId channel = CameraId::top)
  {
    bytes_ = encode(m);
    return feed(bytes_, channel);
  }
  const Image& image() { return mm.blackboard().get<Image>("Image"); }
  std::vector<uint8_t> bytes_;  ///< the last message fed by feed(spl::image_t)
  static std::vector<uint8_t> encode(const spl::image_t& m)
  {
    std::vector<uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
  }
};

spl::image_t makeImage(int64_t frameId, int width = 8, int height = 4)
{
  spl::image_t m{};
  m.frame_id = frameId;
  m.camera = spl::image_t::CAMERA_TOP;
  m.width = width;
  m.height = height;
  m.row_stride = 2 * width;
  m.pixel_format = spl::image_t::FORMAT_YUYV;
  m.fx = m.fy = 500;
  m.cx = width / 2.0;
  m.cy = height / 2.0;
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::memcpy(m.rotation, r, sizeof r);
  m.translation[2] = 0.5;
  m.size = m.row_stride * height;
  for(int i = 0; i < m.size; ++i)
    m.data.push_back(static_cast<uint8_t>(i));
  return m;
}

void setDeclaredSize(std::vector<uint8_t>& bytes, int32_t size)
{
  spl::image_t empty{};
  const std::size_t at = static_cast<std::size_t>(empty.getEncodedSize()) - 4;
  const uint32_t v = static_cast<uint32_t>(size);
  bytes[at] = uint8_t(v >> 24); bytes[at + 1] = uint8_t(v >> 16); bytes[at + 2] = uint8_t(v >> 8); bytes[at + 3] = uint8_t(v);
}

void testLengthFields()
{
  Receiver r;
  auto bytes = Receiver::encode(makeImage(1));
  auto neg = bytes;
  setDeclaredSize(neg, -5);
  CHECK(r.feed(neg).reason == RejectReason::decodeFailed);
  auto huge = bytes;
  setDeclaredSize(huge, 2000000000);  // LCM's decoder would allocate 2 GB before failing
  CHECK(r.feed(huge).reason == RejectReason::decodeFailed);
  CHECK(r.feed(std::vector<uint8_t>(bytes.begin(), bytes.begin() + 20)).reason == RejectReason::decodeFailed);
  auto padded = bytes;
  padded.push_back(0);
  CHECK(r.feed(padded).reason == RejectReason::decodeFailed);
  CHECK(r.feed(std::vector<uint8_t>{}).reason == RejectReason::decodeFailed);
  CHECK(r.feed(bytes).accepted);
}

void testYuyvWithStride()
{
  Receiver r;
  spl::image_t m = makeImage(1, 4, 2);
  m.row_stride = 12;  // 8 bytes of pixels + 4 of padding per row
  m.size = 24;
  m.data.assign(24, 0);
  for(int row = 0; row < 2; ++row)
    for(int i = 0; i < 8; ++i)
      m.data[row * 12 + i] = static_cast<uint8_t>(10 * row + i);
  const ImageStatus& s = r.feed(m);
  CHECK(s.accepted);
  const Image& img = r.image();
  CHECK(img.valid && img.width() == 4 && img.height() == 2);
  CHECK(img.y(0, 1) == 10 && img.u(1, 1) == 11 && img.y(1, 1) == 12 && img.v(3, 1) == 17);
}

void testYuyvInPlace()
{
  // a YUYV image is the message's own bytes (no copy); after a rejected frame the image holds no
  // pixels any more, so nothing can read a message that is gone
  Receiver r;
  const auto bytes = Receiver::encode(makeImage(1));
  CHECK(r.feed(bytes).accepted);
  const Image& img = r.image();
  CHECK(img.yuyv.data == bytes.data() + (bytes.size() - 64));  // 8x4 YUYV = 64 bytes at the end
  CHECK(img.y(1, 0) == 2 && img.u(3, 3) == 3 * 16 + 5);
  CHECK(!r.feed(std::vector<uint8_t>{1, 2, 3}).accepted);
  CHECK(!img.valid && img.yuyv.empty());
  CHECK(r.feed(makeImage(2)).accepted && img.valid && img.width() == 8);
}

void testRgbFormats()
{
  Receiver r;
  cv::Mat rgb(2, 4, CV_8UC3, cv::Scalar(255, 0, 0));  // pure red, RGB order
  spl::image_t m = makeImage(1, 4, 2);
  m.pixel_format = spl::image_t::FORMAT_RGB8;
  m.row_stride = 12;
  m.size = 24;
  m.data.assign(rgb.data, rgb.data + 24);
  CHECK(r.feed(m).accepted);
  CHECK(std::abs(r.image().y(0, 0) - 76) <= 1 && std::abs(r.image().u(0, 0) - 85) <= 1 && r.image().v(0, 0) == 255);
  m.pixel_format = spl::image_t::FORMAT_BGR8;  // same bytes read as BGR: blue
  m.frame_id = 2;
  CHECK(r.feed(m).accepted);
  CHECK(std::abs(r.image().y(0, 0) - 29) <= 1 && r.image().u(0, 0) == 255);
  m.pixel_format = spl::image_t::FORMAT_GRAY8;
  m.frame_id = 3;
  m.row_stride = 4;
  m.size = 8;
  m.data.assign(8, 77);
  CHECK(r.feed(m).accepted);
  CHECK(r.image().y(3, 1) == 77 && r.image().u(3, 1) == 128);
  cv::Mat bgr(16, 16, CV_8UC3, cv::Scalar(0, 200, 0));
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", bgr, jpeg);
  m.pixel_format = spl::image_t::FORMAT_MJPEG;
  m.frame_id = 4;
  m.width = m.height = 16;
  m.cx = m.cy = 8;
  m.row_stride = 0;
  m.size = static_cast<int32_t>(jpeg.size());
  m.data = jpeg;
  CHECK(r.feed(m).accepted);
  CHECK(std::abs(r.image().y(8, 8) - 117) <= 3);  // 0.587 * 200
  m.frame_id = 5;
  m.width = 32;  // header disagrees with the JPEG
  m.cx = 16;
  CHECK(r.feed(m).reason == RejectReason::sizeMismatch);
  m.frame_id = 6;
  m.width = 16;
  m.cx = 8;
  m.data.assign(m.data.size(), 0x55);  // not a JPEG
  CHECK(r.feed(m).reason == RejectReason::sizeMismatch);
}

void testChecks()
{
  Receiver r;
  auto expect = [&](spl::image_t m, RejectReason reason) {
    const ImageStatus& s = r.feed(m);
    CHECK(!s.accepted && s.reason == reason && !s.detail.empty());
    CHECK(!r.image().valid);
  };
  spl::image_t m = makeImage(1);
  m.width = 7; m.row_stride = 14; m.size = 56; m.data.resize(56);
  expect(m, RejectReason::badDimensions);  // odd width cannot be YUYV
  m = makeImage(1); m.height = -4;
  expect(m, RejectReason::badDimensions);
  m = makeImage(1); m.pixel_format = 9;
  expect(m, RejectReason::unknownFormat);
  m = makeImage(1); m.row_stride = 15;
  expect(m, RejectReason::badStride);
  m = makeImage(1); m.size -= 1; m.data.pop_back();
  expect(m, RejectReason::sizeMismatch);
  m = makeImage(1); m.fy = std::nan("");
  expect(m, RejectReason::badIntrinsics);
  m = makeImage(1); m.cx = -3;
  expect(m, RejectReason::badIntrinsics);
  m = makeImage(1); m.translation[1] = std::numeric_limits<double>::infinity();
  expect(m, RejectReason::badPose);
  m = makeImage(1); m.rotation[0] = 2;  // not orthonormal
  expect(m, RejectReason::badPose);
  m = makeImage(1); m.rotation[0] = -1;  // a reflection
  m.rotation[4] = 1; m.rotation[8] = 1;
  expect(m, RejectReason::badPose);
  m = makeImage(1); m.translation[2] = -0.1;  // below the ground
  expect(m, RejectReason::badPose);
  m = makeImage(1); m.camera = spl::image_t::CAMERA_BOTTOM;
  expect(m, RejectReason::cameraMismatch);
  CHECK(r.feed(makeImage(1), CameraId::top).accepted);  // and the next good frame is fine
  CHECK(r.image().valid);
}

void testFrameIds()
{
  Receiver r;
  CHECK(r.feed(makeImage(10)).accepted);
  CHECK(r.feed(makeImage(11)).accepted && !r.feed(makeImage(12)).frameIdJump);
  CHECK(r.feed(makeImage(12)).reason == RejectReason::duplicateFrame);
  CHECK(r.feed(makeImage(5)).reason == RejectReason::outOfOrder);
  const ImageStatus& j = r.feed(makeImage(20));
  CHECK(j.accepted && j.frameIdJump);
  const ImageStatus& restart = r.feed(makeImage(100000));
  CHECK(restart.accepted && restart.frameIdJump);
  const ImageStatus& back = r.feed(makeImage(0));  // publisher restarted: far below, accepted as a jump
  CHECK(back.accepted && back.frameIdJump);
  // ids at the ends of int64 (found by fuzzing: the differences overflowed)
  CHECK(r.feed(makeImage(INT64_MAX)).accepted);
  CHECK(r.feed(makeImage(INT64_MIN + 2)).frameIdJump);
  CHECK(r.feed(makeImage(INT64_MAX)).frameIdJump);
}

void testPose()
{
  Receiver r;
  spl::image_t m = makeImage(1);
  const double c = std::cos(0.3), s = std::sin(0.3);
  const double rot[9] = {c, 0, s, 0, 1, 0, -s, 0, c};  // pitched down by 0.3 rad
  std::memcpy(m.rotation, rot, sizeof rot);
  m.translation[0] = 0.05;
  CHECK(r.feed(m).accepted);
  const CameraMatrix& cm = r.mm.blackboard().get<CameraMatrix>("CameraMatrix");
  CHECK(cm.valid);
  const Eigen::Vector3d axis = cm.cameraToRobot.linear() * Eigen::Vector3d::UnitX();
  CHECK_NEAR(axis.z(), -s, 1e-12);
  CHECK_NEAR(cm.cameraToRobot.translation().x(), 0.05, 1e-12);
}

/// An NV12 message of width x height with row_stride bytes per row of both planes; Y(x, y) = 3x + 7y,
/// U = 100 + bx + 2by, V = 200 - bx - by of block (bx, by); padding bytes 0xEE.
spl::image_t makeNv12(int64_t frameId, int width, int height, int stride)
{
  spl::image_t m = makeImage(frameId, width, height);
  m.pixel_format = spl::image_t::FORMAT_NV12;
  m.row_stride = stride;
  m.size = stride * height * 3 / 2;
  m.data.assign(static_cast<std::size_t>(m.size), 0xEE);
  for(int y = 0; y < height; ++y)
    for(int x = 0; x < width; ++x)
      m.data[static_cast<std::size_t>(y * stride + x)] = static_cast<uint8_t>(3 * x + 7 * y);
  for(int by = 0; by < height / 2; ++by)
    for(int bx = 0; bx < width / 2; ++bx)
    {
      const std::size_t at = static_cast<std::size_t>((height + by) * stride + 2 * bx);
      m.data[at] = static_cast<uint8_t>(100 + bx + 2 * by);
      m.data[at + 1] = static_cast<uint8_t>(200 - bx - by);
    }
  return m;
}

void testNv12()
{
  // both planes are the message's bytes (no copy), padded rows included; every pixel of a 2 x 2
  // block has the block's chroma
  Receiver r;
  const auto bytes = Receiver::encode(makeNv12(1, 8, 6, 12));
  const ImageStatus& s = r.feed(bytes);
  CHECK(s.accepted);
  const Image& img = r.image();
  CHECK(img.valid && img.isNv12() && img.hasPixels() && img.width() == 8 && img.height() == 6);
  CHECK(img.yuyv.empty());
  const uint8_t* pixels = bytes.data() + (bytes.size() - 12 * 9);
  CHECK(img.nv12Y.data == pixels && img.nv12Y.step[0] == 12);
  CHECK(img.nv12UV.data == pixels + 12 * 6 && img.nv12UV.step[0] == 12 && img.nv12UV.cols == 4 && img.nv12UV.rows == 3);
  bool same = true;
  for(int y = 0; y < 6; ++y)
    for(int x = 0; x < 8; ++x)
      same = same && img.y(x, y) == uint8_t(3 * x + 7 * y) && img.u(x, y) == uint8_t(100 + x / 2 + 2 * (y / 2)) &&
             img.v(x, y) == uint8_t(200 - x / 2 - y / 2);
  CHECK(same);
  // a YUYV frame after it: the layout switches back and the planes are gone
  CHECK(r.feed(makeImage(2)).accepted && !img.isNv12() && img.nv12Y.empty() && img.width() == 8 && img.height() == 4);
  CHECK(r.feed(makeNv12(3, 8, 6, 8)).accepted && img.isNv12() && img.nv12Y.step[0] == 8);
  CHECK(!r.feed(std::vector<uint8_t>{1, 2, 3}).accepted);
  CHECK(!img.valid && img.nv12Y.empty() && img.nv12UV.empty());
}

void testNv12Checks()
{
  // every NV12 rule rejects with its reason (the process counts rejections by reason) and a detail
  Receiver r;
  auto expect = [&](const spl::image_t& m, RejectReason reason) {
    const ImageStatus& s = r.feed(m);
    CHECK(!s.accepted && s.reason == reason && !s.detail.empty());
    CHECK(!r.image().valid);
  };
  spl::image_t m = makeNv12(1, 8, 6, 8);
  m.height = 5; m.cy = 2.5;  // odd height: no whole 2 x 2 blocks (size as 8 * 5 * 3 / 2 would be)
  m.size = 60; m.data.resize(60);
  expect(m, RejectReason::badDimensions);
  m = makeNv12(1, 8, 6, 8);
  m.width = 7; m.cx = 3.5; m.row_stride = 7; m.size = 63; m.data.resize(63);
  expect(m, RejectReason::badDimensions);
  m = makeNv12(1, 8, 6, 8);
  m.row_stride = 6; m.size = 54; m.data.resize(54);  // stride shorter than a row
  expect(m, RejectReason::badStride);
  m = makeNv12(1, 8, 6, 8);
  m.size = 8 * 6; m.data.resize(48);  // the Y plane alone
  expect(m, RejectReason::sizeMismatch);
  m = makeNv12(1, 8, 6, 8);
  m.size = 8 * 6 * 2; m.data.resize(96);  // YUYV's size
  expect(m, RejectReason::sizeMismatch);
  m = makeNv12(1, 8, 6, 10);
  m.size = 8 * 6 * 3 / 2; m.data.resize(72);  // size of stride 8 with stride 10
  expect(m, RejectReason::sizeMismatch);
  CHECK(r.feed(makeNv12(1, 8, 6, 10)).accepted);  // and a good one after them
}

} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"length_fields", testLengthFields}, {"yuyv_stride", testYuyvWithStride}, {"yuyv_in_place", testYuyvInPlace}, {"formats", testRgbFormats},
      {"checks", testChecks},              {"frame_ids", testFrameIds},         {"pose", testPose},
      {"nv12", testNv12},                  {"nv12_checks", testNv12Checks}};
  return testing_support::runCases(argc, argv, cases);
}
