#include "eeball/ros2/BridgeInputs.h"

#include <cmath>

namespace eeball::ros2
{
namespace
{
constexpr std::size_t rememberedStamps = 512;  // ~4 s of two 60 Hz cameras
}

BridgeInputs::BridgeInputs(const BridgeConfig& config, int64_t firstFrameId)
  : config_(config), tf_(static_cast<int64_t>(config.maxTfAgeMs * 1e6)), intrinsics_(config.cameras.size()),
    nextFrameId_(config.cameras.size(), firstFrameId), warned_(config.cameras.size())
{
}

void BridgeInputs::reject(const std::string& reason, const std::string& detail, bool image)
{
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    first = (image ? counters_.rejected : counters_.inputsRejected)[reason]++ == 0;
  }
  if(first && onFirstProblem)
    onFirstProblem(reason, detail);
}

void BridgeInputs::onTf(const uint8_t* cdr, std::size_t size, bool isStatic)
{
  const DecodeResult r = decodeTfMessage(cdr, size, transforms_);
  if(!r)
  {
    reject("tf_undecodable", r.error, false);
    return;
  }
  for(const TransformStampedMsg& t : transforms_)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.transformsReceived;
    }
    const TfBuffer::AddResult a = tf_.add(t, isStatic);
    if(a != TfBuffer::AddResult::ok)
      reject(TfBuffer::name(a), t.header.frameId + " -> " + t.childFrameId, false);
  }
}

void BridgeInputs::onCameraInfo(std::size_t camera, const uint8_t* cdr, std::size_t size)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.cameraInfosReceived;
  }
  const DecodeResult r = decodeCameraInfo(cdr, size, info_);
  if(!r)
  {
    reject("camera_info_undecodable", r.error, false);
    return;
  }
  std::string error, warning;
  auto k = intrinsicsOf(info_, error, warning);
  if(!k)
  {
    reject("camera_info_invalid", config_.cameras[camera].cameraInfoTopic + ": " + error, false);
    return;
  }
  if(!warning.empty() && warned_[camera] != warning && onFirstProblem)
    onFirstProblem("camera_info_distortion", config_.cameras[camera].cameraInfoTopic + ": " + warning);
  warned_[camera] = warning;
  intrinsics_[camera] = k;
}

bool BridgeInputs::onImage(std::size_t camera, const uint8_t* cdr, std::size_t size, std::vector<uint8_t>& out)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.imagesReceived;
  }
  const CameraTopics& cam = config_.cameras[camera];
  const DecodeResult r = decodeImage(cdr, size, image_);
  if(!r)
  {
    reject("image_undecodable", cam.imageTopic + ": " + r.error);
    return false;
  }
  std::string detail;
  const std::string why = checkImage(image_, config_.maxWidth, config_.maxHeight, detail);
  if(!why.empty())
  {
    if(why == "unknown_encoding")
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& names = counters_.unknownEncodings;  // by name, for the first few names a sender uses
      ++names[names.size() < 32 || names.count(image_.encoding) ? image_.encoding : std::string("(others)")];
    }
    reject(why, cam.imageTopic + ": " + detail);
    return false;
  }
  if(!intrinsics_[camera])
  {
    reject("camera_info_missing", cam.imageTopic + ": no valid camera info on " + cam.cameraInfoTopic + " yet");
    return false;
  }
  const int64_t stampNs = image_.header.stamp.nanos();
  if(stampNs <= 0)
  {
    reject("bad_stamp", cam.imageTopic + ": stamp " + std::to_string(image_.header.stamp.sec) + " s");
    return false;
  }
  Eigen::Isometry3d groundFromOptical;
  const TfBuffer::LookupResult l = tf_.lookup(config_.groundFrame, image_.header.frameId, stampNs, groundFromOptical);
  if(l != TfBuffer::LookupResult::ok)
  {
    reject(TfBuffer::name(l), cam.imageTopic + ": " + config_.groundFrame + " -> '" + image_.header.frameId + "'");
    return false;
  }
  Eigen::Isometry3d groundFromCamera = groundFromOptical;
  groundFromCamera.linear() = groundFromOptical.linear() * opticalFromCamera();

  spl::image_t fields{};
  fields.utime = stampNs / 1000;
  fields.frame_id = nextFrameId_[camera]++;
  fields.camera = cam.camera;
  encodeImageMessage(image_, *intrinsics_[camera], groundFromCamera, fields, out);
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.imagesForwarded;
  if(stamps_.emplace(std::make_pair(cam.camera, fields.utime), image_.header.stamp).second)
    stampOrder_.emplace_back(cam.camera, fields.utime);
  while(stampOrder_.size() > rememberedStamps)
  {
    stamps_.erase(stampOrder_.front());
    stampOrder_.pop_front();
  }
  return true;
}

RosTime BridgeInputs::stampOf(int8_t camera, int64_t utime) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  if(auto it = stamps_.find({camera, utime}); it != stamps_.end())
    return it->second;
  return RosTime::fromNanos(utime * 1000);
}

BridgeInputs::Counters BridgeInputs::counters() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}
}  // namespace eeball::ros2
