#pragma once
// The ros2_bridge's configuration (config/ros2/*.toml, docs/ros2.md): which ROS 2 topics carry
// the cameras, camera infos and transforms, the frames, the QoS, the domain and the LCM side.
// Unknown keys and wrong types are errors that name the file and line.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace eeball::ros2
{
struct QosSettings
{
  bool reliable = false;
  bool transientLocal = false;
  int depth = 5;
};

struct CameraTopics
{
  std::string name;            ///< "top" or "bottom"
  int8_t camera = 0;           ///< image_t::CAMERA_*
  std::string imageTopic;      ///< ROS name, e.g. "/camera/image_raw" (on DDS: rt/camera/image_raw)
  std::string cameraInfoTopic;
  std::string lcmChannel;      ///< CAMERA_TOP / CAMERA_BOTTOM
};

struct BridgeConfig
{
  std::string file;
  int domain = 0;                  ///< ROS_DOMAIN_ID wins when it is set
  std::string groundFrame = "base_footprint";
  std::string tfTopic = "/tf", tfStaticTopic = "/tf_static";
  double maxTfAgeMs = 50;
  std::vector<CameraTopics> cameras;
  uint32_t maxWidth = 2560, maxHeight = 1920;

  QosSettings imageQos{false, false, 5};         ///< ROS 2 sensor data: best effort, volatile, keep last 5
  QosSettings cameraInfoQos{false, false, 5};
  QosSettings tfQos{true, false, 100};           ///< tf2's listener: reliable, keep last 100
  QosSettings tfStaticQos{true, true, 100};      ///< /tf_static is latched: transient local
  QosSettings outputQos{true, false, 10};        ///< percepts, model, diagnostics: reliable

  std::string perceptTopic = "/eeball/ball_percept";
  std::string modelTopic = "/eeball/ball_model";
  std::string diagnosticsTopic = "/diagnostics";

  std::string lcmUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";
  std::string perceptChannel = "BALL_PERCEPT", modelChannel = "BALL_MODEL", timingChannel = "PERCEPTION_TIMING";
  std::string bridgeTimingChannel = "ROS2_BRIDGE_TIMING";  ///< the bridge's own counters (timing_t)
};

/// Reads and checks a bridge config file; throws framework::ConfigError.
BridgeConfig loadBridgeConfig(const std::string& path);
BridgeConfig parseBridgeConfig(const std::string& text, const std::string& path);

/// "rt" + the ROS topic name ("/tf" -> "rt/tf"); a name without the leading slash gets one
std::string ddsTopicName(const std::string& rosTopic);

/// The DDS domain ROS_DOMAIN_ID names (ROS 2's rule): std::nullopt when it is unset or empty;
/// std::invalid_argument ("ROS_DOMAIN_ID must be 0..232, not 'x'") when it is not an integer in 0..232.
std::optional<int> rosDomainFromEnvironment();
}  // namespace eeball::ros2
