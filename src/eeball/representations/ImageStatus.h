#pragma once
// Whether the current frame was accepted, and if not, why. Provided by ImageReceiver; the
// state_* reasons come from the camera-matrix provider (CameraMatrix.reason) of an accepted image.
#include <cstdint>
#include <string>

enum class RejectReason : int8_t
{
  none = 0,
  tooLarge,        ///< message bigger than the configured limit (checked before decoding)
  decodeFailed,    ///< not an image_t: wrong fingerprint, truncated, inconsistent length
  cameraMismatch,  ///< image_t.camera disagrees with the channel
  badDimensions,   ///< width/height zero, negative, odd for YUYV or above the limits
  unknownFormat,   ///< pixel_format not one of image_t.FORMAT_*
  badStride,       ///< row_stride smaller than a row
  sizeMismatch,    ///< size != row_stride * height (or an undecodable JPEG)
  badIntrinsics,   ///< fx, fy, cx, cy not finite or implausible
  badPose,         ///< rotation/translation not finite, not a rotation, camera below ground
  duplicateFrame,  ///< frame_id seen just before on this camera
  outOfOrder,      ///< frame_id older than the last one, within the reorder window
  // no camera pose for the capture time (CameraMatrixProvider, from ROBOT_STATE); appended, so the
  // numbers and names above stay as they were
  stateMissing,    ///< no robot state at or before the image's capture time
  stateStale,      ///< the robot states around the capture time are too old / too far apart
  stateInvalid,    ///< a robot state needed holds NaN or infinity, or gives an implausible pose
  count
};

inline const char* rejectReasonName(RejectReason r)
{
  switch(r)
  {
    case RejectReason::none: return "none";
    case RejectReason::tooLarge: return "too_large";
    case RejectReason::decodeFailed: return "decode_failed";
    case RejectReason::cameraMismatch: return "camera_mismatch";
    case RejectReason::badDimensions: return "bad_dimensions";
    case RejectReason::unknownFormat: return "unknown_format";
    case RejectReason::badStride: return "bad_stride";
    case RejectReason::sizeMismatch: return "size_mismatch";
    case RejectReason::badIntrinsics: return "bad_intrinsics";
    case RejectReason::badPose: return "bad_pose";
    case RejectReason::duplicateFrame: return "duplicate_frame";
    case RejectReason::outOfOrder: return "out_of_order";
    case RejectReason::stateMissing: return "state_missing";
    case RejectReason::stateStale: return "state_stale";
    case RejectReason::stateInvalid: return "state_invalid";
    case RejectReason::count: break;
  }
  return "unknown";
}

struct ImageStatus
{
  bool accepted = false;
  RejectReason reason = RejectReason::none;
  std::string detail;        ///< human-readable, e.g. "size 100 != row_stride 1280 * height 480"
  bool frameIdJump = false;  ///< accepted, but frame_id did not follow the previous one
  int64_t frameId = -1;      ///< as decoded (-1 when undecodable)
  int64_t utime = 0;
};
