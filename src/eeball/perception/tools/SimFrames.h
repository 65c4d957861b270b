#pragma once
// The frames eeball-simulate --out DIR writes (DIR/frames.jsonl, one JSON object per image: file,
// frame_id, utime, camera, fx, fy, cx, cy, rotation, translation, ground_truth, ...), as the
// perception tools (extract_candidates, run_perception, frame_bench) read them.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"

namespace eeball::tools
{
struct SimFrame
{
  std::string file;    ///< the image's path (DIR joined)
  std::string name;    ///< as written in frames.jsonl
  int64_t frameId = -1, utime = 0;
  int camera = 0;      ///< 0 top, 1 bottom
  double fx = NAN, fy = NAN, cx = NAN, cy = NAN;
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< camera-to-robot, row-major
  double t[3] = {0, 0, 0};
  bool poseOk = false;  ///< finite intrinsics and a complete pose
  bool nv12 = false;    ///< "pixel_format": "nv12": a raw NV12 file (eeball-simulate --pixel-format nv12), else
                        ///< an image file OpenCV reads
  int width = 0, height = 0;  ///< from frames.jsonl (needed for a raw NV12 file)
  bool hasOdometry = false;  ///< the scenarios: the robot's odometry (x m, y m, rotation rad) at the capture time
  double odometry[3] = {0, 0, 0};
  nlohmann::json groundTruth;
};

/// A number field of j, def when it is missing, null or not a number.
double jsonNumber(const nlohmann::json& j, const char* key, double def = NAN);
/// camera, intrinsics and pose of j into f (poseOk false when any is missing or not finite).
void readPose(const nlohmann::json& j, SimFrame& f);
/// One frames.jsonl record (file joined to dir; camera, pose, size, pixel format, ground truth).
SimFrame frameFromRecord(const nlohmann::json& record, const std::filesystem::path& dir);
/// Every frame of dir/frames.jsonl (the first limit ones when limit >= 0); blank lines are skipped,
/// anything else that is not a frame object throws with the file and line.
std::vector<SimFrame> readSimFrames(const std::filesystem::path& dir, long limit = -1);
/// The process's inputs for a frame whose pixels are bgr (even width): Image (YUYV), CameraInfo
/// and CameraMatrix, valid when the frame's intrinsics and pose are.
void fillRepresentations(const SimFrame& f, const cv::Mat& bgr, Image& image, CameraInfo& info, CameraMatrix& matrix);
/// fillRepresentations without the pixels (the image's pixels already set, width x height): the frame's
/// ids and camera, CameraInfo and CameraMatrix.
void fillCamera(const SimFrame& f, int width, int height, Image& image, CameraInfo& info, CameraMatrix& matrix);
/// Reads the frame's file and fills the representations as fillRepresentations: an image file as
/// YUYV, a raw NV12 file as an NV12 Image whose planes point into pixels (kept by the caller for
/// the frame). False with why set when the file is missing, unreadable, of odd width or (NV12) not
/// width * height * 3/2 bytes; the representations are then left as they were.
bool loadFrame(const SimFrame& f, cv::Mat& pixels, Image& image, CameraInfo& info, CameraMatrix& matrix,
               std::string& why);
} // namespace eeball::tools
