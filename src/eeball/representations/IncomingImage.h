#pragma once
// The raw bytes of one image_t message as they came off the wire; written by
// the process (not a module) before each frame. The bytes stay valid for the frame.
#include <cstddef>
#include <cstdint>

#include "eeball/representations/CameraInfo.h"

struct IncomingImage
{
  const uint8_t* data = nullptr;
  std::size_t size = 0;
  CameraId channelCamera = CameraId::top;  ///< which camera channel it arrived on
  int64_t receiveUtime = 0;                ///< wall clock at receipt, µs
};
