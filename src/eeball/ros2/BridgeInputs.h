#pragma once
// The ROS 2 -> LCM half of the bridge, without DDS (so that tests and fuzzers drive it with bytes):
// transforms and camera infos update its state; an image becomes an encoded image_t with the
// camera's pose at the image's stamp, or is dropped with a reason. Every drop is counted by reason.
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "eeball/ros2/BridgeConfig.h"
#include "eeball/ros2/ImageConversion.h"
#include "eeball/ros2/RosMessages.h"
#include "eeball/ros2/TfBuffer.h"

namespace eeball::ros2
{
class BridgeInputs
{
public:
  /// firstFrameId: the frame_id of each camera's first image (later ones count up from it)
  BridgeInputs(const BridgeConfig& config, int64_t firstFrameId);

  /// A TFMessage from /tf (isStatic false) or /tf_static; bad transforms are counted and skipped.
  void onTf(const uint8_t* cdr, std::size_t size, bool isStatic);
  void onCameraInfo(std::size_t camera, const uint8_t* cdr, std::size_t size);
  /// The image of config.cameras[camera]: true and the encoded image_t in out, or false (counted).
  bool onImage(std::size_t camera, const uint8_t* cdr, std::size_t size, std::vector<uint8_t>& out);

  /// The ROS stamp of an image this bridge forwarded, by the utime it gave it (percepts carry the
  /// utime; the stamp goes back exactly). A utime it does not remember: the utime itself.
  RosTime stampOf(int8_t camera, int64_t utime) const;

  struct Counters
  {
    int64_t imagesReceived = 0, imagesForwarded = 0;
    int64_t transformsReceived = 0, cameraInfosReceived = 0;
    std::map<std::string, int64_t> rejected;          ///< images, by reason (each image counts once)
    std::map<std::string, int64_t> inputsRejected;    ///< transforms and camera infos, by reason
    std::map<std::string, int64_t> unknownEncodings;  ///< images rejected as unknown_encoding, by encoding
  };
  Counters counters() const;
  /// The first problem of each kind, once: (reason, detail) for the log
  std::function<void(const std::string&, const std::string&)> onFirstProblem;

private:
  void reject(const std::string& reason, const std::string& detail, bool image = true);

  const BridgeConfig& config_;
  TfBuffer tf_;
  std::vector<std::optional<Intrinsics>> intrinsics_;
  std::vector<int64_t> nextFrameId_;
  std::vector<std::string> warned_;   ///< distortion warnings already given, per camera
  ImageMsg image_;
  CameraInfoMsg info_;
  std::vector<TransformStampedMsg> transforms_;

  mutable std::mutex mutex_;          ///< guards counters_ and stamps_ (read from the LCM thread)
  Counters counters_;
  std::map<std::pair<int8_t, int64_t>, RosTime> stamps_;  ///< the last forwarded images' stamps
  std::deque<std::pair<int8_t, int64_t>> stampOrder_;      ///< their keys, oldest first
};
}  // namespace eeball::ros2
