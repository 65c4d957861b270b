#pragma once
// A V4L2 capture device in memory, behind the camera's V4l2Device interface: it negotiates
// formats like a driver (adjusts what it cannot do instead of failing), hands out mmap buffers,
// fills queued buffers with numbered frames on poll(), and stalls or disappears (ENODEV) on cue.
// Its clocks advance only when it is polled or slept on, so every timestamp is known exactly.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <linux/videodev2.h>
#include <sys/mman.h>

#include "eeball/camera/V4l2Device.h"

namespace eeball::camera::test
{
class FakeV4l2Device : public V4l2Device
{
public:
  // ---- what the device can do
  std::vector<std::pair<int, int>> sizes{{640, 480}, {1280, 960}};  ///< first: what it falls back to
  uint32_t pixelFormat = V4L2_PIX_FMT_YUYV;  ///< what S_FMT answers whatever was asked (NV12: a Booster K1 camera)
  uint32_t askedPixelFormat = 0;      ///< what the last S_FMT asked for
  int rowPadding = 0;                 ///< extra bytes per row (bytesperline > 2 * width; NV12: > width)
  bool captureCapability = true, streamingCapability = true, timePerFrame = true;
  int maxFps = 30;
  uint32_t maxBuffers = 8;
  bool exists = true;                 ///< open() fails with ENOENT while false
  bool monotonicTimestamps = true;    ///< else V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN
  int64_t frameIntervalUs = 33333;
  int64_t captureToDequeueUs = 5000;  ///< a frame's driver stamp is this much before poll() returns
  struct Control
  {
    uint32_t id;
    std::string label;
    int32_t minimum, maximum, value;
    uint32_t type = V4L2_CTRL_TYPE_INTEGER;
    uint32_t flags = 0;
  };
  std::vector<Control> controls{
      {V4L2_CID_BRIGHTNESS, "Brightness", -255, 255, 0},
      {V4L2_CID_CONTRAST, "Contrast", 0, 255, 32},
      {V4L2_CID_SATURATION, "Saturation", 0, 255, 64},
      {V4L2_CID_AUTO_WHITE_BALANCE, "White Balance, Automatic", 0, 1, 1, V4L2_CTRL_TYPE_BOOLEAN},
      {V4L2_CID_GAIN, "Gain", 0, 1023, 32},
      {V4L2_CID_WHITE_BALANCE_TEMPERATURE, "White Balance Temperature", 2500, 6500, 4500},
      {V4L2_CID_SHARPNESS, "Sharpness", 0, 9, 4},
      {V4L2_CID_EXPOSURE_AUTO, "Auto Exposure", 0, 3, 0, V4L2_CTRL_TYPE_MENU},
      {V4L2_CID_EXPOSURE_ABSOLUTE, "Exposure Time, Absolute", 1, 2500, 250},
      {V4L2_CID_CAMERA_CLASS, "Camera Controls", 0, 0, 0, V4L2_CTRL_TYPE_CTRL_CLASS},
  };

  // ---- what it will do
  int64_t stallAfterFrames = -1;      ///< after this many frames in total no frame comes (until reopened)
  int64_t loseAfterFrames = -1;       ///< after this many frames the device is gone: DQBUF fails with ENODEV
  int openFailuresAfterLoss = 0;      ///< ... and that many opens fail (ENOENT) before it is back
  int64_t corruptFrame = -1;          ///< this frame number comes with V4L2_BUF_FLAG_ERROR
  int64_t shortFrame = -1;            ///< this frame number has half its bytes

  // ---- what happened
  int opens = 0, failedOpens = 0, closes = 0, streamOns = 0, streamOffs = 0, munmaps = 0;
  std::vector<int64_t> sleeps;
  std::vector<std::pair<uint32_t, int32_t>> controlWrites;
  int64_t framesDelivered = 0;
  int requestedFps = 0;
  int width = 0, height = 0;

  // ---- clocks
  int64_t mono = 4000000000;                        ///< 4000 s after boot
  int64_t wallMinusMono = 1767225600000000 - 4000000000;  ///< wall = 2026-01-01 00:00:00 at mono 4000 s

  std::size_t queuedCount() const { return queued_.size(); }
  std::size_t bufferCount() const { return buffers_.size(); }
  bool open_() const { return fd_ >= 0; }

  int open(const std::string&) override
  {
    if(!exists || pendingOpenFailures_ > 0)
    {
      if(pendingOpenFailures_ > 0 && --pendingOpenFailures_ == 0)
        exists = true;
      ++failedOpens;
      errno = ENOENT;
      return -1;
    }
    ++opens;
    fd_ = 100 + opens;
    if(stalled_)
      stallOver_ = true;  // a stalled device works again once it is reopened
    return fd_;
  }
  int close(int fd) override
  {
    if(fd != fd_)
      return fail(EBADF);
    ++closes;
    fd_ = -1;
    streaming_ = false;
    buffers_.clear();
    queued_.clear();
    ready_.clear();
    gone_ = false;
    return 0;
  }
  int ioctl(int fd, unsigned long request, void* arg) override
  {
    if(fd != fd_)
      return fail(EBADF);
    if(gone_ && request != VIDIOC_STREAMOFF && request != VIDIOC_REQBUFS)
      return fail(ENODEV);
    switch(request)
    {
      case VIDIOC_QUERYCAP:
      {
        auto* c = static_cast<v4l2_capability*>(arg);
        *c = {};
        std::strcpy(reinterpret_cast<char*>(c->driver), "fake");
        std::strcpy(reinterpret_cast<char*>(c->card), "Fake NAO camera");
        c->device_caps = (captureCapability ? V4L2_CAP_VIDEO_CAPTURE : 0) | (streamingCapability ? V4L2_CAP_STREAMING : 0);
        c->capabilities = c->device_caps | V4L2_CAP_DEVICE_CAPS;
        return 0;
      }
      case VIDIOC_S_FMT:
      {
        auto* f = static_cast<v4l2_format*>(arg);
        if(f->type != V4L2_BUF_TYPE_VIDEO_CAPTURE)
          return fail(EINVAL);
        if(streaming_)
          return fail(EBUSY);
        v4l2_pix_format& p = f->fmt.pix;
        auto it = std::find(sizes.begin(), sizes.end(), std::make_pair(int(p.width), int(p.height)));
        const auto size = it != sizes.end() ? *it : sizes.front();  // a driver adjusts, it does not fail
        p.width = uint32_t(size.first);
        p.height = uint32_t(size.second);
        askedPixelFormat = p.pixelformat;
        p.pixelformat = pixelFormat;
        p.field = V4L2_FIELD_NONE;
        const bool nv12 = pixelFormat == V4L2_PIX_FMT_NV12;  // Y plane, then the UV plane, one bytesperline
        p.bytesperline = p.width * (nv12 ? 1 : 2) + uint32_t(rowPadding);
        p.sizeimage = p.bytesperline * p.height * (nv12 ? 3 : 2) / 2;
        frameBytes_ = p.sizeimage;
        width = size.first;
        height = size.second;
        stride_ = p.bytesperline;
        return 0;
      }
      case VIDIOC_G_PARM:
      case VIDIOC_S_PARM:
      {
        auto* s = static_cast<v4l2_streamparm*>(arg);
        if(request == VIDIOC_S_PARM)
        {
          if(!timePerFrame)
            return fail(EINVAL);
          const v4l2_fract t = s->parm.capture.timeperframe;
          requestedFps = t.numerator ? int(t.denominator / t.numerator) : 0;
          fps_ = std::min(requestedFps, maxFps);
        }
        s->parm.capture = {};
        s->parm.capture.capability = timePerFrame ? V4L2_CAP_TIMEPERFRAME : 0;
        s->parm.capture.timeperframe = {1, uint32_t(fps_)};
        return 0;
      }
      case VIDIOC_QUERYCTRL:
      {
        auto* q = static_cast<v4l2_queryctrl*>(arg);
        const Control* found = nullptr;
        if(q->id & V4L2_CTRL_FLAG_NEXT_CTRL)
        {
          const uint32_t after = q->id & ~uint32_t(V4L2_CTRL_FLAG_NEXT_CTRL);
          for(const Control& c : controls)
            if(c.id > after && (!found || c.id < found->id))
              found = &c;
        }
        else
          found = find(q->id);
        if(!found)
          return fail(EINVAL);
        *q = {};
        q->id = found->id;
        std::strncpy(reinterpret_cast<char*>(q->name), found->label.c_str(), sizeof q->name - 1);
        q->minimum = found->minimum;
        q->maximum = found->maximum;
        q->step = 1;
        q->default_value = found->value;
        q->type = found->type;
        q->flags = found->flags;
        return 0;
      }
      case VIDIOC_S_CTRL:
      case VIDIOC_G_CTRL:
      {
        auto* c = static_cast<v4l2_control*>(arg);
        Control* ctl = find(c->id);
        if(!ctl)
          return fail(EINVAL);
        if(request == VIDIOC_G_CTRL)
        {
          c->value = ctl->value;
          return 0;
        }
        if(c->value < ctl->minimum || c->value > ctl->maximum)
          return fail(ERANGE);
        ctl->value = c->value;
        controlWrites.emplace_back(c->id, c->value);
        return 0;
      }
      case VIDIOC_REQBUFS:
      {
        auto* r = static_cast<v4l2_requestbuffers*>(arg);
        if(r->memory != V4L2_MEMORY_MMAP)
          return fail(EINVAL);
        if(streaming_)
          return fail(EBUSY);
        r->count = std::min(r->count, maxBuffers);
        buffers_.assign(r->count, std::vector<uint8_t>(frameBytes_));
        queued_.clear();
        ready_.clear();
        return 0;
      }
      case VIDIOC_QUERYBUF:
      {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if(b->index >= buffers_.size())
          return fail(EINVAL);
        b->length = uint32_t(buffers_[b->index].size());
        b->m.offset = b->index * 4096;
        return 0;
      }
      case VIDIOC_QBUF:
      {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if(b->index >= buffers_.size() || std::count(queued_.begin(), queued_.end(), b->index) ||
           std::count_if(ready_.begin(), ready_.end(), [&](const Ready& r) { return r.index == b->index; }))
          return fail(EINVAL);
        queued_.push_back(b->index);
        return 0;
      }
      case VIDIOC_DQBUF:
      {
        auto* b = static_cast<v4l2_buffer*>(arg);
        if(ready_.empty())
          return fail(EAGAIN);
        const Ready r = ready_.front();
        ready_.pop_front();
        b->index = r.index;
        b->bytesused = r.bytes;
        b->sequence = r.sequence;
        b->timestamp.tv_sec = r.stamp / 1000000;
        b->timestamp.tv_usec = r.stamp % 1000000;
        b->flags = (monotonicTimestamps ? V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC : V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN) |
                   (r.error ? V4L2_BUF_FLAG_ERROR : 0);
        return 0;
      }
      case VIDIOC_STREAMON:
        if(buffers_.empty())
          return fail(EINVAL);
        streaming_ = true;
        ++streamOns;
        return 0;
      case VIDIOC_STREAMOFF:
        streaming_ = false;
        ++streamOffs;
        ready_.clear();
        queued_.clear();
        return gone_ ? fail(ENODEV) : 0;
      default:
        return fail(ENOTTY);
    }
  }
  void* mmap(std::size_t length, int fd, off_t offset) override
  {
    const std::size_t index = std::size_t(offset / 4096);
    if(fd != fd_ || offset % 4096 || index >= buffers_.size() || length > buffers_[index].size())
    {
      errno = EINVAL;
      return MAP_FAILED;
    }
    return buffers_[index].data();
  }
  int munmap(void*, std::size_t) override
  {
    ++munmaps;
    return 0;
  }
  int poll(int fd, int timeoutMs) override
  {
    if(fd != fd_)
      return fail(EBADF);
    if(gone_)
      return 1;  // readable: DQBUF then fails with ENODEV, as a removed USB camera does
    if(loseAfterFrames >= 0 && framesDelivered >= loseAfterFrames && !lost_)
    {
      lost_ = gone_ = true;
      exists = false;
      pendingOpenFailures_ = openFailuresAfterLoss;
      if(pendingOpenFailures_ == 0)
        exists = true;
      return 1;
    }
    if(!ready_.empty())
      return 1;
    const bool stall = stallAfterFrames >= 0 && framesDelivered >= stallAfterFrames && !stallOver_;
    if(!streaming_ || queued_.empty() || stall)
    {
      if(stall)
        stalled_ = true;
      mono += int64_t(timeoutMs) * 1000;
      return 0;
    }
    mono += frameIntervalUs;
    const uint32_t index = queued_.front();
    queued_.pop_front();
    std::vector<uint8_t>& buf = buffers_[index];
    const int64_t n = framesDelivered++;
    for(std::size_t i = 0; i < buf.size(); ++i)
      buf[i] = uint8_t((n * 7 + int64_t(i)) & 0xff);  // frame n's pattern
    Ready r;
    r.index = index;
    r.sequence = uint32_t(n);
    r.stamp = mono - captureToDequeueUs;
    r.bytes = uint32_t(n == shortFrame ? buf.size() / 2 : buf.size());
    r.error = n == corruptFrame;
    ready_.push_back(r);
    return 1;
  }
  int64_t monotonicMicros() override { return mono; }
  int64_t wallMicros() override { return mono + wallMinusMono; }
  void sleepMicros(int64_t us) override
  {
    sleeps.push_back(us);
    mono += us;
  }

  /// the byte frame n has at position i
  static uint8_t pattern(int64_t n, std::size_t i) { return uint8_t((n * 7 + int64_t(i)) & 0xff); }
  bool stalled() const { return stalled_; }

private:
  int fail(int e)
  {
    errno = e;
    return -1;
  }
  Control* find(uint32_t id)
  {
    for(Control& c : controls)
      if(c.id == id)
        return &c;
    return nullptr;
  }
  struct Ready
  {
    uint32_t index = 0, sequence = 0, bytes = 0;
    int64_t stamp = 0;
    bool error = false;
  };
  int fd_ = -1;
  bool streaming_ = false, gone_ = false, lost_ = false, stalled_ = false, stallOver_ = false;
  int pendingOpenFailures_ = 0;
  uint32_t stride_ = 0;
  uint32_t frameBytes_ = 0;
  int fps_ = 30;
  std::vector<std::vector<uint8_t>> buffers_;
  std::deque<uint32_t> queued_;
  std::deque<Ready> ready_;
};
} // namespace eeball::camera::test
