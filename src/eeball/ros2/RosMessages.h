#pragma once
// The ROS 2 messages the bridge reads, decoded from their CDR bytes (Cdr.h) with every length
// checked, and written (for tests, fuzz corpora and the Python peers' cross-checks). The field
// order is that of the public definitions (builtin_interfaces, std_msgs, sensor_msgs,
// geometry_msgs, tf2_msgs). An Image's pixels stay in the received buffer: ImageMsg::data points
// into it, so decoding copies nothing but the header fields.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace eeball::ros2
{
struct RosTime
{
  int32_t sec = 0;
  uint32_t nanosec = 0;
  /// nanoseconds since the epoch
  int64_t nanos() const { return static_cast<int64_t>(sec) * 1000000000LL + nanosec; }
  static RosTime fromNanos(int64_t ns);
};

struct Header
{
  RosTime stamp;
  std::string frameId;
};

/// sensor_msgs/msg/Image; data views the decoded buffer (valid while that buffer is)
struct ImageMsg
{
  Header header;
  uint32_t height = 0, width = 0;
  std::string encoding;
  uint8_t isBigendian = 0;
  uint32_t step = 0;
  const uint8_t* data = nullptr;
  uint32_t dataSize = 0;
};

/// sensor_msgs/msg/CameraInfo (the fields the bridge uses and the rest it must skip)
struct CameraInfoMsg
{
  Header header;
  uint32_t height = 0, width = 0;
  std::string distortionModel;
  std::vector<double> d;
  std::array<double, 9> k{}, r{};
  std::array<double, 12> p{};
  uint32_t binningX = 0, binningY = 0;
  uint32_t roiX = 0, roiY = 0, roiHeight = 0, roiWidth = 0;
  bool roiDoRectify = false;
};

/// geometry_msgs/msg/TransformStamped
struct TransformStampedMsg
{
  Header header;             ///< frame_id: the parent frame
  std::string childFrameId;
  double translation[3] = {0, 0, 0};
  double rotation[4] = {0, 0, 0, 1};  ///< quaternion x, y, z, w
};

/// The result of a decode: empty error when it succeeded.
struct DecodeResult
{
  std::string error;
  explicit operator bool() const { return error.empty(); }
};

DecodeResult decodeImage(const uint8_t* cdr, std::size_t size, ImageMsg& out);
DecodeResult decodeCameraInfo(const uint8_t* cdr, std::size_t size, CameraInfoMsg& out);
/// tf2_msgs/msg/TFMessage: at most maxTransforms transforms
DecodeResult decodeTfMessage(const uint8_t* cdr, std::size_t size, std::vector<TransformStampedMsg>& out,
                             uint32_t maxTransforms = 10000);

std::vector<uint8_t> encodeImage(const ImageMsg& m);
std::vector<uint8_t> encodeCameraInfo(const CameraInfoMsg& m);
std::vector<uint8_t> encodeTfMessage(const std::vector<TransformStampedMsg>& transforms);
}  // namespace eeball::ros2
