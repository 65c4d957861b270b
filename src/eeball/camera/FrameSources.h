#pragma once
// Recorded images as a camera: a folder of PNG/JPEG frames (with frames.jsonl as
// eeball-simulate --out writes it, or a NAME.json sidecar beside each image) and video files
// (cv::VideoCapture). The sidecar of a frame may carry its camera, capture time, intrinsics,
// pose and robot state; the camera process decides which of them it uses.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "eeball/kinematics/NaoKinematics.h"

namespace eeball::camera
{
/// An unreadable folder, list file or video (exit code 4 in the camera process).
class SourceError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct Sidecar
{
  std::optional<int> camera;            ///< 0 top, 1 bottom ("camera": 0 | 1 | "top" | "bottom")
  std::optional<int64_t> utime;         ///< "utime", µs since the epoch
  bool hasIntrinsics = false;           ///< "fx", "fy", "cx", "cy" (all four)
  double fx = 0, fy = 0, cx = 0, cy = 0;
  bool hasPose = false;                 ///< "rotation" (9 numbers row-major, or 3 rows) and "translation" (3)
  double rotation[9] = {};
  double translation[3] = {};
  std::optional<kinematics::RobotState> robotState;  ///< "robot_state": {"utime", "joints", "imu", "support"}
};

/// Reads a sidecar object; throws std::runtime_error naming the field that is wrong.
Sidecar parseSidecar(const std::string& jsonText);

struct SourceFrame
{
  cv::Mat bgr;                    ///< the decoded image, CV_8UC3, even width (an odd last column is cut)
  std::vector<uint8_t> jpeg;      ///< the file's bytes when it is a JPEG of exactly bgr (MJPEG passes them on)
  std::string name;               ///< file name or "FILE frame N"
  std::string group;              ///< frames of one tick (both cameras of one instant) share it
  Sidecar sidecar;
};

class FrameSource
{
public:
  virtual ~FrameSource() = default;
  enum class Next
  {
    frame,
    skipped,  ///< an unreadable frame: why says which and why; the source goes on
    end,
  };
  virtual Next next(SourceFrame& out, std::string& why) = 0;
  /// Starts again from the first frame (--loop).
  virtual void rewind() = 0;
  virtual std::string describe() const = 0;
};

/// DIR/frames.jsonl if it exists (one JSON object per line with "file", relative to DIR, and the
/// sidecar fields), otherwise every *.png, *.jpg, *.jpeg in DIR in name order with an optional
/// NAME.json beside NAME.png. Throws SourceError when the folder or frames.jsonl cannot be read or
/// holds no frame at all.
std::unique_ptr<FrameSource> openFolder(const std::string& dir);

/// A video file through cv::VideoCapture. Throws SourceError when it cannot be opened or its
/// first frame cannot be read.
std::unique_ptr<FrameSource> openVideo(const std::string& file);

/// Makes the width even (YUYV pairs) by cutting the last column.
cv::Mat evenWidth(const cv::Mat& bgr);
} // namespace eeball::camera
