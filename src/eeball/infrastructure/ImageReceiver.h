#pragma once
// Decodes and validates one image_t from the wire and provides the image, its
// intrinsics and its camera pose. YUYV and NV12 frames are provided as the message's bytes
// (no copy); RGB, BGR, grey and MJPEG are converted to YUYV. A message that fails any check is rejected
// with a reason (ImageStatus) and every later module sees invalid inputs.
// The pose fields are checked only where the config chooses ImageReceiver to provide
// CameraMatrix (the pose-in-image path); with CameraMatrixProvider (the kinematics path) an
// image may come without a pose (all zeros) and its pose fields are ignored.
#include <cstdint>
#include <optional>

#include "eeball/framework/Module.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ImageStatus.h"
#include "eeball/representations/IncomingImage.h"
#include "spl/image_t.hpp"

// ImageStatus comes first: its update decodes the message once for all four.
MODULE(ImageReceiver,
  REQUIRES(IncomingImage),
  PROVIDES(ImageStatus),
  PROVIDES(Image),
  PROVIDES(CameraInfo),
  PROVIDES(CameraMatrix),
  PARAMETER(int, maxMessageBytes, 16 << 20, 1024, 1 << 30),  // larger messages are not decoded
  PARAMETER(int, maxWidth, 2560, 2, 16384),
  PARAMETER(int, maxHeight, 1920, 2, 16384),
  PARAMETER(int, reorderWindow, 100, 0, 1000000),   // older frame_ids within this are stale, beyond it a restart
  PARAMETER(double, maxRotationError, 1e-3, 1e-9, 0.5),  // max |R^T R - I| entry
  PARAMETER(double, maxCameraHeight, 3.0, 0.01, 100.0),  // metres above the ground
  PARAMETER(bool, requireCameraMatch, true));

class ImageReceiver : public ImageReceiverBase
{
public:
  /// Checks a decoded message; returns the reason and fills detail when it is unusable.
  RejectReason validate(const spl::image_t& msg, std::string& detail) const;
  /// Decodes raw bytes without trusting the length fields (LCM's own decoder would
  /// allocate whatever 'size' says before noticing the buffer is shorter). Every field but the
  /// pixels is decoded into msg (msg.data stays empty, msg.size is the pixel byte count); pixels
  /// points at the pixel bytes inside data.
  static RejectReason decode(const uint8_t* data, std::size_t size, spl::image_t& msg, const uint8_t*& pixels,
                             std::string& detail);

private:
  void init() override;
  void update(ImageStatus& status) override;
  void update(Image& image) override;
  void update(CameraInfo& info) override;
  void update(CameraMatrix& matrix) override;

  bool convertPixels(const spl::image_t& msg, const uint8_t* pixels, std::string& detail);

  spl::image_t msg_;          ///< the fields of the current message (no pixels: see decode)
  const uint8_t* pixels_ = nullptr;  ///< its pixel bytes, inside IncomingImage (valid for the frame)
  cv::Mat yuyv_;              ///< the accepted frame, packed YUYV: the message's bytes or owned_
  cv::Mat nv12Y_, nv12UV_;    ///< the accepted NV12 frame's planes, in the message's bytes
  cv::Mat owned_;             ///< YUYV converted from the other formats, reused across frames
  cv::Mat scratch_;           ///< conversion buffer (MJPEG decode)
  bool accepted_ = false;
  bool checkPose_ = true;     ///< chosen to provide CameraMatrix (init)
  std::optional<int64_t> lastFrameId_;
};
