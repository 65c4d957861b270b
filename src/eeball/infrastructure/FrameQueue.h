#pragma once
// A bounded queue of raw camera messages between the LCM receive thread and
// the processing thread. When full, the oldest frame is dropped (and counted):
// a robot wants the newest image, never an unbounded backlog. Buffers are
// recycled, so steady-state operation allocates nothing.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <algorithm>
#include <cstring>
#include <deque>
#include <mutex>
#include <vector>

#include "eeball/representations/CameraInfo.h"

namespace eeball::infrastructure
{
struct RawFrame
{
  CameraId camera = CameraId::top;
  int64_t receiveUtime = 0;
  std::vector<uint8_t> bytes;
};

class FrameQueue
{
public:
  explicit FrameQueue(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  /// Copies a message in; drops the oldest queued frame when full. Returns false if one was dropped.
  bool push(CameraId camera, int64_t receiveUtime, const void* data, std::size_t size)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    bool dropped = false;
    RawFrame frame;
    if(queue_.size() >= capacity_)
    {
      frame = std::move(queue_.front());  // reuse the dropped frame's buffer
      queue_.pop_front();
      ++dropped_;
      dropped = true;
    }
    else if(!free_.empty())
    {
      frame = std::move(free_.back());
      free_.pop_back();
    }
    frame.camera = camera;
    frame.receiveUtime = receiveUtime;
    // every buffer grows to the largest message seen, so recycling settles into no allocation at all
    largest_ = std::max(largest_, size);
    if(frame.bytes.capacity() < largest_)
      frame.bytes.reserve(largest_);
    frame.bytes.resize(size);
    if(size)
      std::memcpy(frame.bytes.data(), data, size);
    queue_.push_back(std::move(frame));
    cv_.notify_one();
    return !dropped;
  }

  /// Waits up to timeout for a frame; moves it into out (out's old buffer is recycled).
  bool pop(RawFrame& out, std::chrono::milliseconds timeout)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if(!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); }))
      return false;
    if(out.bytes.capacity() > 0 && free_.size() < capacity_ + 1)
      free_.push_back(std::move(out));
    out = std::move(queue_.front());
    queue_.pop_front();
    return true;
  }

  int64_t dropped() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<RawFrame> queue_;
  std::vector<RawFrame> free_;
  int64_t dropped_ = 0;
  std::size_t largest_ = 0;
};
} // namespace eeball::infrastructure
