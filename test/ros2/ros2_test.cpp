// The ROS 2 bridge without DDS: CDR decoding, the transform tree, every encoding into image_t,
// and bad input rejected and counted by BridgeInputs.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>

#include "../common/Check.h"
#include "eeball/framework/Config.h"
#include "eeball/ros2/BridgeConfig.h"
#include "eeball/ros2/BridgeInputs.h"
#include "eeball/ros2/Cdr.h"
#include "eeball/ros2/ImageConversion.h"
#include "eeball/ros2/RosMessages.h"
#include "eeball/ros2/TfBuffer.h"

namespace
{
using namespace eeball::ros2;

constexpr double degree = std::numbers::pi / 180.0;

TransformStampedMsg transform(const std::string& parent, const std::string& child, int64_t stampNs,
                              const Eigen::Vector3d& t, const Eigen::Quaterniond& q)
{
  TransformStampedMsg m;
  m.header.stamp = RosTime::fromNanos(stampNs);
  m.header.frameId = parent;
  m.childFrameId = child;
  for(int i = 0; i < 3; ++i)
    m.translation[i] = t(i);
  m.rotation[0] = q.x();
  m.rotation[1] = q.y();
  m.rotation[2] = q.z();
  m.rotation[3] = q.w();
  return m;
}

double angleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b)
{
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

void cdrRoundtrip()
{
  std::vector<uint8_t> pixels(6 * 4 * 2);
  for(std::size_t i = 0; i < pixels.size(); ++i)
    pixels[i] = static_cast<uint8_t>(i * 7);
  ImageMsg img;
  img.header = {{1766400000, 123456789}, "cam_optical_frame"};
  img.height = 4;
  img.width = 6;
  img.encoding = "yuv422_yuy2";
  img.step = 12;
  img.data = pixels.data();
  img.dataSize = static_cast<uint32_t>(pixels.size());
  const std::vector<uint8_t> bytes = encodeImage(img);
  ImageMsg back;
  CHECK(decodeImage(bytes.data(), bytes.size(), back));
  CHECK(back.header.stamp.sec == 1766400000 && back.header.stamp.nanosec == 123456789);
  CHECK(back.header.frameId == "cam_optical_frame");
  CHECK(back.height == 4 && back.width == 6 && back.step == 12 && back.encoding == "yuv422_yuy2");
  CHECK(back.dataSize == pixels.size() && std::memcmp(back.data, pixels.data(), pixels.size()) == 0);
  CHECK(back.data >= bytes.data() && back.data < bytes.data() + bytes.size());  // a view, not a copy
  // every truncation is an error, never a read past the end
  int truncatedRejected = 0;
  for(std::size_t n = 0; n < bytes.size(); ++n)
    truncatedRejected += decodeImage(bytes.data(), n, back) ? 0 : 1;
  CHECK(truncatedRejected == static_cast<int>(bytes.size()));

  CameraInfoMsg info;
  info.header = {{5, 6}, "cam_optical_frame"};
  info.height = 480;
  info.width = 640;
  info.distortionModel = "plumb_bob";
  info.d = {0, 0, 0, 0, 0};
  info.k = {500, 0, 320, 0, 510, 240, 0, 0, 1};
  info.p[0] = 500;
  info.roiDoRectify = true;
  const auto infoBytes = encodeCameraInfo(info);
  CameraInfoMsg infoBack;
  CHECK(decodeCameraInfo(infoBytes.data(), infoBytes.size(), infoBack));
  CHECK(infoBack.k == info.k && infoBack.d == info.d && infoBack.distortionModel == "plumb_bob");
  CHECK(infoBack.width == 640 && infoBack.height == 480 && infoBack.roiDoRectify && infoBack.p[0] == 500);

  std::vector<TransformStampedMsg> tfs = {
    transform("base_footprint", "torso", 1000, {0.1, 0.2, 0.3}, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))),
    transform("torso", "head", 2000, {0, 0, 0.5}, Eigen::Quaterniond::Identity())};
  const auto tfBytes = encodeTfMessage(tfs);
  std::vector<TransformStampedMsg> tfBack;
  CHECK(decodeTfMessage(tfBytes.data(), tfBytes.size(), tfBack));
  CHECK(tfBack.size() == 2 && tfBack[1].childFrameId == "head" && tfBack[0].header.frameId == "base_footprint");
  CHECK(tfBack[0].translation[1] == 0.2 && tfBack[0].rotation[3] == tfs[0].rotation[3]);
  CHECK(tfBack[1].header.stamp.nanos() == 2000);

  // a hand-made big-endian TFMessage: XCDR1 aligns the doubles to 8 counted from the byte after
  // the header (offset 32 here), XCDR2 to 4 (offset 28)
  std::vector<uint8_t> xcdr2 = {0x00, 0x06, 0x00, 0x00,  // XCDR2 plain, big endian
                                0x00, 0x00, 0x00, 0x01,  // one transform
                                0x00, 0x00, 0x00, 0x07,  // sec 7
                                0x00, 0x00, 0x00, 0x09,  // nanosec 9
                                0x00, 0x00, 0x00, 0x02, 'a', 0x00, 0x00, 0x00,  // frame_id "a", pad
                                0x00, 0x00, 0x00, 0x02, 'b', 0x00, 0x00, 0x00}; // child "b", pad to 28
  const double values[7] = {1.5, -2.0, 0.25, 0, 0, 0, 1};
  std::vector<uint8_t> doubles;
  for(double v : values)
  {
    uint64_t u;
    std::memcpy(&u, &v, 8);
    for(int i = 7; i >= 0; --i)
      doubles.push_back(static_cast<uint8_t>(u >> (8 * i)));
  }
  std::vector<uint8_t> xcdr1 = xcdr2;
  xcdr1[1] = 0x00;  // CDR_BE
  xcdr1.insert(xcdr1.end(), {0, 0, 0, 0});
  xcdr1.insert(xcdr1.end(), doubles.begin(), doubles.end());
  xcdr2.insert(xcdr2.end(), doubles.begin(), doubles.end());
  for(const auto* sample : {&xcdr1, &xcdr2})
  {
    CHECK(decodeTfMessage(sample->data(), sample->size(), tfBack));
    CHECK(tfBack.size() == 1 && tfBack[0].header.stamp.sec == 7 && tfBack[0].header.stamp.nanosec == 9);
    CHECK(tfBack[0].header.frameId == "a" && tfBack[0].childFrameId == "b");
    CHECK(tfBack[0].translation[0] == 1.5 && tfBack[0].translation[1] == -2.0 && tfBack[0].rotation[3] == 1);
  }
  // read with the other alignment, the doubles come out wrong or short
  std::vector<uint8_t> swapped = xcdr2;
  swapped[1] = 0x00;
  CHECK(!decodeTfMessage(swapped.data(), swapped.size(), tfBack));

  // hostile lengths: a sequence count beyond the bytes, a string without NUL, an unknown encapsulation
  std::vector<uint8_t> huge = {0x00, 0x01, 0, 0, 0xff, 0xff, 0xff, 0x7f};
  CHECK(!decodeTfMessage(huge.data(), huge.size(), tfBack) && tfBack.empty());
  std::vector<uint8_t> noNul = bytes;
  noNul[4 + 8 + 4 + img.header.frameId.size()] = 'x';  // the frame_id's NUL
  CHECK(!decodeImage(noNul.data(), noNul.size(), back));
  std::vector<uint8_t> mutableEnc = bytes;
  mutableEnc[1] = 0x03;  // PL_CDR_LE: parameter lists are not read
  const DecodeResult r = decodeImage(mutableEnc.data(), mutableEnc.size(), back);
  CHECK(!r && r.error.find("encapsulation") != std::string::npos);
}

void tfPose()
{
  // base_footprint -> torso (dynamic: two samples 10 ms apart) -> head (static) -> camera optical (static)
  TfBuffer buffer(50'000'000);
  const int64_t t0 = 1'766'400'000'000'000'000LL, t1 = t0 + 10'000'000;
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(10 * degree, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q1(Eigen::AngleAxisd(30 * degree, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(4 * degree, Eigen::Vector3d::UnitY()));
  CHECK(buffer.add(transform("base_footprint", "torso", t0, {0.00, 0.0, 0.40}, q0), false) == TfBuffer::AddResult::ok);
  CHECK(buffer.add(transform("base_footprint", "torso", t1, {0.02, 0.01, 0.42}, q1), false) == TfBuffer::AddResult::ok);
  const Eigen::Quaterniond qHead(Eigen::AngleAxisd(20 * degree, Eigen::Vector3d::UnitY()));
  CHECK(buffer.add(transform("torso", "head", 0, {0.05, 0, 0.2}, qHead), true) == TfBuffer::AddResult::ok);
  // REP 103 optical frame: z forward, x right, y down
  Eigen::Matrix3d opticalAxes;
  opticalAxes << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  CHECK(buffer.add(transform("head", "cam_optical", 0, {0.06, 0, 0.03}, Eigen::Quaterniond(opticalAxes)), true) ==
        TfBuffer::AddResult::ok);

  // a quarter of the way from t0 to t1
  const int64_t at = t0 + 2'500'000;
  Eigen::Isometry3d got;
  CHECK(buffer.lookup("base_footprint", "cam_optical", at, got) == TfBuffer::LookupResult::ok);
  Eigen::Isometry3d torso = Eigen::Isometry3d::Identity();
  torso.linear() = q0.slerp(0.25, q1).toRotationMatrix();
  torso.translation() = Eigen::Vector3d(0.005, 0.0025, 0.405);
  Eigen::Isometry3d head = Eigen::Isometry3d::Identity(), cam = Eigen::Isometry3d::Identity();
  head.linear() = qHead.toRotationMatrix();
  head.translation() = Eigen::Vector3d(0.05, 0, 0.2);
  cam.linear() = opticalAxes;
  cam.translation() = Eigen::Vector3d(0.06, 0, 0.03);
  const Eigen::Isometry3d expected = torso * head * cam;
  CHECK((got.translation() - expected.translation()).norm() < 1e-9);
  CHECK(angleBetween(got.linear(), expected.linear()) < 1e-9);

  // image_t's camera frame: x forward (optical z), y left, z up
  const Eigen::Matrix3d camera = got.linear() * opticalFromCamera();
  CHECK((camera.col(0) - got.linear().col(2)).norm() < 1e-12);
  CHECK((camera.col(1) + got.linear().col(0)).norm() < 1e-12);
  CHECK((camera.col(2) + got.linear().col(1)).norm() < 1e-12);
  CHECK(std::abs(camera.determinant() - 1.0) < 1e-12);

  // the other way round, and between two leaves
  Eigen::Isometry3d inverse;
  CHECK(buffer.lookup("cam_optical", "base_footprint", at, inverse) == TfBuffer::LookupResult::ok);
  CHECK(((inverse * got).matrix() - Eigen::Matrix4d::Identity()).norm() < 1e-9);
  Eigen::Isometry3d headFromCam;
  CHECK(buffer.lookup("head", "cam_optical", 0, headFromCam) == TfBuffer::LookupResult::ok);  // static links only
  CHECK((headFromCam.matrix() - cam.matrix()).norm() < 1e-12);

  // a sample exactly at the stamp; the newest one for a stamp up to maxAge after it; nothing later
  CHECK(buffer.lookup("base_footprint", "torso", t1, got) == TfBuffer::LookupResult::ok);
  CHECK(angleBetween(got.linear(), q1.toRotationMatrix()) < 1e-12);
  CHECK(buffer.lookup("base_footprint", "torso", t1 + 40'000'000, got) == TfBuffer::LookupResult::ok);
  CHECK(buffer.lookup("base_footprint", "torso", t1 + 60'000'000, got) == TfBuffer::LookupResult::stale);
  CHECK(buffer.lookup("base_footprint", "torso", t0 - 1, got) == TfBuffer::LookupResult::missing);
  CHECK(buffer.lookup("base_footprint", "nowhere_frame", at, got) == TfBuffer::LookupResult::unknownFrame);
  // samples further apart than maxAge are not interpolated
  CHECK(buffer.add(transform("base_footprint", "torso", t1 + 200'000'000, {0, 0, 0.4}, q0), false) ==
        TfBuffer::AddResult::ok);
  CHECK(buffer.lookup("base_footprint", "torso", t1 + 100'000'000, got) == TfBuffer::LookupResult::stale);
  // a second tree
  CHECK(buffer.add(transform("map", "odom", 0, {1, 0, 0}, Eigen::Quaterniond::Identity()), true) == TfBuffer::AddResult::ok);
  CHECK(buffer.lookup("odom", "cam_optical", at, got) == TfBuffer::LookupResult::noPath);

  // bad transforms are refused
  TransformStampedMsg nan = transform("base_footprint", "torso", t1 + 1, {0, 0, 0.4}, q0);
  nan.translation[2] = std::nan("");
  CHECK(buffer.add(nan, false) == TfBuffer::AddResult::nonFinite);
  TransformStampedMsg longQ = transform("base_footprint", "torso", t1 + 1, {0, 0, 0.4}, q0);
  longQ.rotation[3] = 2.0;
  CHECK(buffer.add(longQ, false) == TfBuffer::AddResult::badQuaternion);
  CHECK(buffer.add(transform("a", "a", 0, {0, 0, 0}, q0), true) == TfBuffer::AddResult::badFrames);
  // a cycle ends in no path, not in a loop
  CHECK(buffer.add(transform("loop_b", "loop_a", 0, {0, 0, 0}, q0), true) == TfBuffer::AddResult::ok);
  CHECK(buffer.add(transform("loop_a", "loop_b", 0, {0, 0, 0}, q0), true) == TfBuffer::AddResult::ok);
  CHECK(buffer.lookup("base_footprint", "loop_a", at, got) == TfBuffer::LookupResult::noPath);
}

/// An image of the given encoding whose bytes are a known pattern, with row padding
struct TestImage
{
  std::vector<uint8_t> bytes;
  ImageMsg msg;
};
TestImage makeImage(const std::string& encoding, uint32_t width, uint32_t height, uint32_t pad)
{
  TestImage t;
  uint32_t bpp = encoding == "rgb8" || encoding == "bgr8" ? 3 : encoding == "mono8" || encoding == "nv12" ? 1 : 2;
  const uint32_t rows = encoding == "nv12" ? height * 3 / 2 : height;
  t.msg.step = width * bpp + pad;
  t.bytes.resize(static_cast<std::size_t>(t.msg.step) * rows);
  for(std::size_t i = 0; i < t.bytes.size(); ++i)
    t.bytes[i] = static_cast<uint8_t>((i * 31 + 7) & 0xff);
  t.msg.header = {{1766400000, 500000}, "cam_optical"};
  t.msg.width = width;
  t.msg.height = height;
  t.msg.encoding = encoding;
  t.msg.data = t.bytes.data();
  t.msg.dataSize = static_cast<uint32_t>(t.bytes.size());
  return t;
}

void encodings()
{
  Intrinsics k{400, 410, 160, 120, 320, 240};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.01, 0.02, 0.5);
  const std::pair<const char*, int8_t> cases[] = {
    {"yuv422_yuy2", spl::image_t::FORMAT_YUYV}, {"yuyv", spl::image_t::FORMAT_YUYV},
    {"rgb8", spl::image_t::FORMAT_RGB8},        {"bgr8", spl::image_t::FORMAT_BGR8},
    {"mono8", spl::image_t::FORMAT_GRAY8},      {"nv12", *formatOfEncoding("nv12")}};
  for(const auto& [encoding, format] : cases)
  {
    // at half the camera info's size: intrinsics scale with it
    TestImage img = makeImage(encoding, 160, 120, 4);
    std::string detail;
    CHECK(checkImage(img.msg, 2560, 1920, detail).empty());
    spl::image_t fields{};
    fields.utime = 42;
    fields.frame_id = 7;
    fields.camera = 1;
    std::vector<uint8_t> out;
    encodeImageMessage(img.msg, k, pose, fields, out);
    spl::image_t m;
    CHECK(m.decode(out.data(), 0, static_cast<int>(out.size())) == static_cast<int>(out.size()));
    CHECK(m.utime == 42 && m.frame_id == 7 && m.camera == 1 && m.pixel_format == format);
    CHECK(m.width == 160 && m.height == 120);
    CHECK(m.fx == 200 && m.fy == 205 && m.cx == 80 && m.cy == 60);
    CHECK(std::abs(m.rotation[2] - std::sin(0.2)) < 1e-15 && m.translation[2] == 0.5 && m.rotation[4] == 1.0);
    const bool converted = std::string(encoding) == "nv12" && !imageHasNv12();
    if(!converted)
    {
      CHECK(m.row_stride == static_cast<int32_t>(img.msg.step));
      CHECK(m.data == img.bytes);
      // the same bytes as LCM's own encoder of the whole message
      std::vector<uint8_t> reference(static_cast<std::size_t>(m.getEncodedSize()));
      m.encode(reference.data(), 0, static_cast<int>(reference.size()));
      CHECK(reference == out);
    }
    else
    {
      // NV12 -> YUYV: Y from the luma plane, U V from the chroma row of y / 2
      CHECK(m.pixel_format == spl::image_t::FORMAT_YUYV && m.row_stride == 320 && m.size == 320 * 120);
      const uint8_t* luma = img.bytes.data();
      const uint8_t* uv = luma + img.msg.step * 120;
      bool same = true;
      for(uint32_t y = 0; y < 120; ++y)
        for(uint32_t x = 0; x < 160; x += 2)
        {
          const uint8_t* p = m.data.data() + y * 320 + 2 * x;
          const uint8_t* c = uv + (y / 2) * img.msg.step + x;
          same = same && p[0] == luma[y * img.msg.step + x] && p[2] == luma[y * img.msg.step + x + 1] &&
                 p[1] == c[0] && p[3] == c[1];
        }
      CHECK(same);
    }
  }
  CHECK(!formatOfEncoding("yuv422"));  // UYVY in ROS: not one of ours
  CHECK(!formatOfEncoding("16UC1"));
}

BridgeConfig testConfig()
{
  return parseBridgeConfig(R"(
[frames]
ground = "base_footprint"
[tf]
max_age_ms = 50
[camera.top]
image_topic = "/cam/image"
camera_info_topic = "/cam/camera_info"
)",
                           "test.toml");
}

void badInput()
{
  const BridgeConfig config = testConfig();
  BridgeInputs inputs(config, 100);
  std::vector<std::string> problems;
  inputs.onFirstProblem = [&](const std::string& reason, const std::string&) { problems.push_back(reason); };
  std::vector<uint8_t> out;
  TestImage img = makeImage("yuyv", 64, 48, 0);
  const int64_t stamp = img.msg.header.stamp.nanos();
  auto send = [&](const ImageMsg& m) {
    const auto bytes = encodeImage(m);
    return inputs.onImage(0, bytes.data(), bytes.size(), out);
  };
  // no camera info yet
  CHECK(!send(img.msg));
  CameraInfoMsg info;
  info.width = 64;
  info.height = 48;
  info.k = {50, 0, 32, 0, 50, 24, 0, 0, 1};
  auto infoBytes = encodeCameraInfo(info);
  inputs.onCameraInfo(0, infoBytes.data(), infoBytes.size());
  // no transform yet: the frame is unknown
  CHECK(!send(img.msg));
  const Eigen::Quaterniond optical(Eigen::Matrix3d((Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished()));
  auto tfBytes = encodeTfMessage({transform("base_footprint", "cam_optical", stamp - 5'000'000, {0, 0, 0.5}, optical)});
  inputs.onTf(tfBytes.data(), tfBytes.size(), false);
  CHECK(send(img.msg));  // 5 ms after the newest sample: used
  spl::image_t m;
  CHECK(m.decode(out.data(), 0, static_cast<int>(out.size())) == static_cast<int>(out.size()));
  CHECK(m.frame_id == 100 && m.utime == stamp / 1000 && m.translation[2] == 0.5);
  // image_t's camera looks along the ground frame's x: its rotation is the identity
  CHECK(std::abs(m.rotation[0] - 1) < 1e-12 && std::abs(m.rotation[4] - 1) < 1e-12 && std::abs(m.rotation[8] - 1) < 1e-12);
  CHECK(inputs.stampOf(0, m.utime).nanos() == stamp);

  ImageMsg wrong = img.msg;
  wrong.encoding = "yuv422";  // UYVY
  CHECK(!send(wrong));
  wrong.encoding = "32FC1";
  CHECK(!send(wrong));
  ImageMsg badStep = img.msg;
  badStep.step = 64;  // YUYV needs 128 bytes a row
  CHECK(!send(badStep));
  ImageMsg shortData = img.msg;
  shortData.dataSize -= 1;
  CHECK(!send(shortData));
  ImageMsg unknownFrame = img.msg;
  unknownFrame.header.frameId = "left_camera_optical";
  CHECK(!send(unknownFrame));
  ImageMsg late = img.msg;
  late.header.stamp = RosTime::fromNanos(stamp + 100'000'000);
  CHECK(!send(late));
  ImageMsg early = img.msg;
  early.header.stamp = RosTime::fromNanos(stamp - 100'000'000);
  CHECK(!send(early));
  // a NaN transform is refused: the buffer keeps the good one, counted
  auto nanTf = transform("base_footprint", "cam_optical", stamp + 100'000'000, {0, 0, 0.5}, optical);
  nanTf.rotation[1] = std::nan("");
  tfBytes = encodeTfMessage({nanTf});
  inputs.onTf(tfBytes.data(), tfBytes.size(), false);
  CHECK(!send(late));
  // truncated samples
  auto bytes = encodeImage(img.msg);
  CHECK(!inputs.onImage(0, bytes.data(), bytes.size() - 10, out));
  inputs.onTf(tfBytes.data(), 9, false);
  inputs.onCameraInfo(0, infoBytes.data(), 20);
  CHECK(send(img.msg));  // still fine after all that

  const BridgeInputs::Counters c = inputs.counters();
  CHECK(c.imagesReceived == 13 && c.imagesForwarded == 2);
  auto count = [&](const char* reason) {
    auto it = c.rejected.find(reason);
    return it == c.rejected.end() ? 0 : it->second;
  };
  CHECK(count("camera_info_missing") == 1);
  CHECK(count("tf_unknown_frame") == 2);   // before any transform, and left_camera_optical
  CHECK(count("unknown_encoding") == 2);
  CHECK(c.unknownEncodings.at("yuv422") == 1 && c.unknownEncodings.at("32FC1") == 1);
  CHECK(count("size_mismatch") == 2);
  CHECK(count("tf_stale") == 2);
  CHECK(count("tf_missing") == 1);
  CHECK(c.inputsRejected.at("tf_nonfinite") == 1);
  CHECK(count("image_undecodable") == 1 && c.inputsRejected.at("tf_undecodable") == 1 &&
        c.inputsRejected.at("camera_info_undecodable") == 1);
  CHECK(c.inputsRejected.size() == 3);
  int64_t rejectedImages = 0;
  for(const auto& [reason, n] : c.rejected)
    rejectedImages += n;
  CHECK(c.rejected.size() == 7);
  CHECK(rejectedImages + c.imagesForwarded == c.imagesReceived);              // every image accounted for
  CHECK(problems.size() == c.rejected.size() + c.inputsRejected.size());      // each kind reported once
}

void configFiles(const std::string& root)
{
  for(const char* f : {"/config/ros2/generic.toml", "/config/ros2/booster_k1.toml"})
  {
    const BridgeConfig c = loadBridgeConfig(root + f);
    CHECK(!c.cameras.empty() && c.groundFrame == "base_footprint");
    CHECK(!c.imageQos.reliable && c.imageQos.depth == 5 && c.outputQos.reliable);
  }
  const BridgeConfig k1 = loadBridgeConfig(root + "/config/ros2/booster_k1.toml");
  CHECK(k1.cameras.size() == 1 && k1.cameras[0].name == "top");
  CHECK(ddsTopicName("/tf") == "rt/tf" && ddsTopicName("camera/image") == "rt/camera/image");
  CHECK_THROWS_WITH(parseBridgeConfig("[camera.top]\nimage_topic = \"/a\"\ncamera_info_topic = \"/b\"\ncolour = 1\n", "x.toml"),
                    "x.toml:4", "unknown setting camera.top.colour");
  CHECK_THROWS_WITH(parseBridgeConfig("[camera.left]\nimage_topic = \"/a\"\n", "x.toml"), "camera.top and camera.bottom");
  CHECK_THROWS_WITH(parseBridgeConfig("[frames]\nground = \"base_footprint\"\n", "x.toml"), "no camera");
  CHECK_THROWS_WITH(parseBridgeConfig("[camera.top]\nimage_topic = \"/a\"\ncamera_info_topic = \"/b\"\n"
                                      "[qos.images]\nreliability = \"sometimes\"\n", "x.toml"),
                    "reliable or best_effort");
}
}  // namespace

void rosDomain()
{
  ::unsetenv("ROS_DOMAIN_ID");
  CHECK(!rosDomainFromEnvironment());
  ::setenv("ROS_DOMAIN_ID", "", 1);
  CHECK(!rosDomainFromEnvironment());  // empty: unset, as ROS 2 reads it
  ::setenv("ROS_DOMAIN_ID", "42", 1);
  CHECK(rosDomainFromEnvironment() == 42);
  for(const char* bad : {"233", "-1", "4x", "x", "99999999999999999999"})
  {
    ::setenv("ROS_DOMAIN_ID", bad, 1);
    const std::string m = testing_support::thrownMessage([] { rosDomainFromEnvironment(); });
    CHECK(m == std::string("ROS_DOMAIN_ID must be 0..232, not '") + bad + "'");
  }
  ::unsetenv("ROS_DOMAIN_ID");
}

int main(int argc, char** argv)
{
  // config: the source tree as the argument after the case name
  const std::string root = argc > 2 ? argv[2] : "";
  const testing_support::Cases cases = {{"cdr", cdrRoundtrip},
                                        {"tf_pose", tfPose},
                                        {"encodings", encodings},
                                        {"bad_input", badInput},
                                        {"ros_domain", rosDomain},
                                        {"config", [&] { configFiles(root); }}};
  return testing_support::runCases(argc, argv, cases, 1);
}
