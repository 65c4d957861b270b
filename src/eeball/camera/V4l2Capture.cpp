#include "eeball/camera/V4l2Capture.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

#include <linux/videodev2.h>
#include <sys/mman.h>

namespace eeball::camera
{
namespace
{
std::string errnoText(int e) { return std::string(std::strerror(e)) + " (errno " + std::to_string(e) + ")"; }

std::string fourcc(uint32_t f)
{
  std::string s;
  for(int i = 0; i < 4; ++i)
  {
    const char c = char((f >> (8 * i)) & 0xff);
    s += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  return s;
}

std::string cString(const uint8_t* p, std::size_t n)
{
  return std::string(reinterpret_cast<const char*>(p), strnlen(reinterpret_cast<const char*>(p), n));
}
} // namespace

std::string normalizeControlName(const std::string& label)
{
  std::string out;
  bool pendingSep = false;
  for(unsigned char c : label)
  {
    if(std::isalnum(c))
    {
      if(pendingSep && !out.empty())
        out += '_';
      pendingSep = false;
      out += char(std::tolower(c));
    }
    else
      pendingSep = true;
  }
  return out;
}

int64_t monotonicToWall(int64_t monotonicUs, int64_t monotonicNowUs, int64_t wallNowUs)
{
  return monotonicUs + (wallNowUs - monotonicNowUs);
}

V4l2Capture::V4l2Capture(V4l2Device& device, V4l2Settings settings) : dev_(device), s_(std::move(settings)) {}

V4l2Capture::~V4l2Capture() { close(); }

int V4l2Capture::xioctl(unsigned long request, void* arg) { return dev_.ioctl(fd_, request, arg); }

void V4l2Capture::fail(V4l2Error::Kind kind, const std::string& what)
{
  const int saved = errno;
  close();
  errno = saved;
  throw V4l2Error(kind, s_.path + ": " + what);
}

void V4l2Capture::open()
{
  close();
  warnings_.clear();
  fd_ = dev_.open(s_.path);
  if(fd_ < 0)
  {
    const int e = errno;
    fd_ = -1;
    throw V4l2Error(V4l2Error::Kind::deviceMissing, s_.path + ": cannot open: " + errnoText(e));
  }
  v4l2_capability cap{};
  if(xioctl(VIDIOC_QUERYCAP, &cap) < 0)
    fail(V4l2Error::Kind::notCapture, "not a V4L2 device (VIDIOC_QUERYCAP: " + errnoText(errno) + ")");
  driver_ = cString(cap.driver, sizeof cap.driver);
  card_ = cString(cap.card, sizeof cap.card);
  const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if(!(caps & V4L2_CAP_VIDEO_CAPTURE))
    fail(V4l2Error::Kind::notCapture, "'" + card_ + "' (" + driver_ + ") is not a video capture device");
  if(!(caps & V4L2_CAP_STREAMING))
    fail(V4l2Error::Kind::notCapture, "'" + card_ + "' (" + driver_ + ") does not support streaming I/O");
  negotiateFormat();
  setFrameRate();
  enumerateControls();
  applyControls();
  mapBuffers();
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if(xioctl(VIDIOC_STREAMON, &type) < 0)
    fail(V4l2Error::Kind::io, "VIDIOC_STREAMON: " + errnoText(errno));
  streaming_ = true;
}

void V4l2Capture::negotiateFormat()
{
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = uint32_t(s_.width);
  fmt.fmt.pix.height = uint32_t(s_.height);
  const uint32_t asked = s_.preferNv12 ? V4L2_PIX_FMT_NV12 : V4L2_PIX_FMT_YUYV;
  const std::string askedName = s_.preferNv12 ? "NV12" : "YUYV";
  fmt.fmt.pix.pixelformat = asked;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if(xioctl(VIDIOC_S_FMT, &fmt) < 0)
    fail(V4l2Error::Kind::formatUnsupported,
         "VIDIOC_S_FMT " + askedName + " " + std::to_string(s_.width) + "x" + std::to_string(s_.height) + ": " +
             errnoText(errno));
  const v4l2_pix_format& p = fmt.fmt.pix;
  // the driver adjusts what it cannot do instead of failing: check what it chose (either layout
  // perception reads is taken, the other one with a warning)
  if(p.pixelformat != V4L2_PIX_FMT_YUYV && p.pixelformat != V4L2_PIX_FMT_NV12)
    fail(V4l2Error::Kind::formatUnsupported,
         "cannot deliver YUYV or NV12 (the driver offers " + fourcc(p.pixelformat) + ")");
  nv12_ = p.pixelformat == V4L2_PIX_FMT_NV12;
  if(p.pixelformat != asked)
    warnings_.push_back("asked for " + askedName + ", the driver delivers " + fourcc(p.pixelformat));
  if(p.field != V4L2_FIELD_NONE && p.field != V4L2_FIELD_ANY)
    fail(V4l2Error::Kind::formatUnsupported, "delivers interlaced frames (field " + std::to_string(p.field) + ")");
  if(int(p.width) != s_.width || int(p.height) != s_.height)
  {
    const std::string got = std::to_string(p.width) + "x" + std::to_string(p.height);
    const std::string want = std::to_string(s_.width) + "x" + std::to_string(s_.height);
    if(!s_.acceptOtherSize)
      fail(V4l2Error::Kind::formatUnsupported,
           "cannot deliver " + fourcc(p.pixelformat) + " " + want + " (the driver offers " + got +
               "; --accept-other-size takes it)");
    warnings_.push_back("asked for " + want + ", the driver delivers " + got);
  }
  if(p.width < 2 || p.height < 1 || p.width % 2 || (nv12_ && p.height % 2))
    fail(V4l2Error::Kind::formatUnsupported, "unusable size " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                                                 (nv12_ ? " (NV12 needs an even width and height)" : " (need an even width)"));
  width_ = int(p.width);
  height_ = int(p.height);
  // NV12 (single plane): bytesperline is the Y plane's stride, the UV plane follows with the same one
  stride_ = std::max<int>(int(p.bytesperline), nv12_ ? width_ : width_ * 2);
  frameBytes_ = std::size_t(stride_) * std::size_t(height_) * (nv12_ ? 3 : 2) / 2;
  sizeImage_ = std::max<uint32_t>(p.sizeimage, uint32_t(frameBytes_));
}

void V4l2Capture::setFrameRate()
{
  fps_ = 0;
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if(xioctl(VIDIOC_G_PARM, &parm) < 0 || !(parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME))
  {
    warnings_.push_back("the driver does not set the frame rate (no V4L2_CAP_TIMEPERFRAME); " +
                        std::to_string(s_.fps) + " fps not requested");
    return;
  }
  parm = {};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1;
  parm.parm.capture.timeperframe.denominator = uint32_t(s_.fps);
  if(xioctl(VIDIOC_S_PARM, &parm) < 0)
  {
    warnings_.push_back("VIDIOC_S_PARM " + std::to_string(s_.fps) + " fps: " + errnoText(errno));
    return;
  }
  const v4l2_fract& t = parm.parm.capture.timeperframe;
  if(t.numerator > 0)
    fps_ = double(t.denominator) / double(t.numerator);
  if(fps_ > 0 && std::abs(fps_ - s_.fps) > 0.01)
    warnings_.push_back("asked for " + std::to_string(s_.fps) + " fps, the driver set " + std::to_string(fps_));
}

void V4l2Capture::enumerateControls()
{
  controls_.clear();
  auto add = [&](const v4l2_queryctrl& q) {
    if((q.flags & V4L2_CTRL_FLAG_DISABLED) || q.type == V4L2_CTRL_TYPE_CTRL_CLASS)
      return;
    V4l2ControlInfo c;
    c.id = q.id;
    c.label = cString(q.name, sizeof q.name);
    c.name = normalizeControlName(c.label);
    c.minimum = q.minimum;
    c.maximum = q.maximum;
    c.step = q.step;
    c.defaultValue = q.default_value;
    c.type = q.type;
    c.flags = q.flags;
    controls_.push_back(c);
  };
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  bool any = false;
  while(xioctl(VIDIOC_QUERYCTRL, &q) == 0)
  {
    any = true;
    add(q);
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  if(any)
    return;
  // old drivers without NEXT_CTRL: the user and camera class ranges one id at a time
  for(uint32_t id = V4L2_CID_BASE; id < V4L2_CID_LASTP1; ++id)
  {
    q = {};
    q.id = id;
    if(xioctl(VIDIOC_QUERYCTRL, &q) == 0)
      add(q);
  }
  for(uint32_t id = V4L2_CID_CAMERA_CLASS_BASE; id < V4L2_CID_CAMERA_CLASS_BASE + 64; ++id)
  {
    q = {};
    q.id = id;
    if(xioctl(VIDIOC_QUERYCTRL, &q) == 0)
      add(q);
  }
}

void V4l2Capture::applyControls()
{
  for(const auto& [name, value] : s_.controls)
  {
    // a structured binding cannot be captured by a lambda before C++20: the name through a reference
    const std::string& wanted = name;
    auto it = std::find_if(controls_.begin(), controls_.end(), [&](const V4l2ControlInfo& c) { return c.name == wanted; });
    if(it == controls_.end())
    {
      std::string known;
      for(const V4l2ControlInfo& c : controls_)
        known += (known.empty() ? "" : ", ") + c.name;
      fail(V4l2Error::Kind::control, "no control '" + name + "' (this device has: " + (known.empty() ? "none" : known) + ")");
    }
    if(it->flags & V4L2_CTRL_FLAG_READ_ONLY)
      fail(V4l2Error::Kind::control, "control '" + name + "' is read-only");
    if(it->type != V4L2_CTRL_TYPE_BUTTON && (value < it->minimum || value > it->maximum))
      fail(V4l2Error::Kind::control, "control '" + name + "' = " + std::to_string(value) + " is outside [" +
                                         std::to_string(it->minimum) + ", " + std::to_string(it->maximum) + "]");
    v4l2_control c{};
    c.id = it->id;
    c.value = int32_t(value);
    if(xioctl(VIDIOC_S_CTRL, &c) < 0)
      fail(V4l2Error::Kind::control, "setting control '" + name + "' = " + std::to_string(value) + ": " + errnoText(errno));
    v4l2_control g{};
    g.id = it->id;
    if(xioctl(VIDIOC_G_CTRL, &g) == 0 && g.value != int32_t(value) && !(it->flags & V4L2_CTRL_FLAG_WRITE_ONLY))
      warnings_.push_back("control '" + name + "' set to " + std::to_string(value) + ", the driver reports " +
                          std::to_string(g.value));
  }
}

void V4l2Capture::mapBuffers()
{
  v4l2_requestbuffers req{};
  req.count = uint32_t(std::max(2, s_.buffers));
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if(xioctl(VIDIOC_REQBUFS, &req) < 0)
    fail(V4l2Error::Kind::io, "VIDIOC_REQBUFS (mmap): " + errnoText(errno));
  if(req.count < 2)
    fail(V4l2Error::Kind::io, "the driver granted " + std::to_string(req.count) + " buffers (need at least 2)");
  buffers_.assign(req.count, Buffer{});
  for(uint32_t i = 0; i < req.count; ++i)
  {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if(xioctl(VIDIOC_QUERYBUF, &b) < 0)
      fail(V4l2Error::Kind::io, "VIDIOC_QUERYBUF " + std::to_string(i) + ": " + errnoText(errno));
    if(b.length < frameBytes_)
      fail(V4l2Error::Kind::io, "buffer " + std::to_string(i) + " holds " + std::to_string(b.length) +
                                    " bytes, a frame needs " + std::to_string(frameBytes_));
    void* p = dev_.mmap(b.length, fd_, off_t(b.m.offset));
    if(p == MAP_FAILED)
      fail(V4l2Error::Kind::io, "mmap of buffer " + std::to_string(i) + ": " + errnoText(errno));
    buffers_[i] = {p, b.length};
    if(xioctl(VIDIOC_QBUF, &b) < 0)
      fail(V4l2Error::Kind::io, "VIDIOC_QBUF " + std::to_string(i) + ": " + errnoText(errno));
  }
}

void V4l2Capture::close()
{
  if(fd_ < 0)
    return;
  if(streaming_)
  {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(VIDIOC_STREAMOFF, &type);  // fails harmlessly on a device that is gone
    streaming_ = false;
  }
  for(Buffer& b : buffers_)
    if(b.start)
      dev_.munmap(b.start, b.length);
  if(!buffers_.empty())
  {
    v4l2_requestbuffers req{};  // count 0 frees the driver's buffers
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    xioctl(VIDIOC_REQBUFS, &req);
  }
  buffers_.clear();
  dev_.close(fd_);
  fd_ = -1;
}

V4l2Capture::Grab V4l2Capture::grab(V4l2Frame& out)
{
  lastError_.clear();
  if(fd_ < 0)
  {
    lastError_ = "device not open";
    return Grab::lost;
  }
  const int64_t deadline = dev_.monotonicMicros() + int64_t(s_.timeoutMs) * 1000;
  for(;;)
  {
    const int64_t left = deadline - dev_.monotonicMicros();
    if(left <= 0)
    {
      lastError_ = "no frame within " + std::to_string(s_.timeoutMs) + " ms";
      return Grab::stall;
    }
    const int r = dev_.poll(fd_, int((left + 999) / 1000));
    if(r < 0)
    {
      if(errno == EINTR)
        return Grab::interrupted;
      lastError_ = "poll: " + errnoText(errno);
      return Grab::lost;
    }
    if(r == 0)
      continue;  // the deadline check above decides
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if(xioctl(VIDIOC_DQBUF, &b) < 0)
    {
      if(errno == EAGAIN)
        continue;  // woken without a buffer
      lastError_ = "VIDIOC_DQBUF: " + errnoText(errno);
      return Grab::lost;
    }
    if(b.index >= buffers_.size())
    {
      lastError_ = "VIDIOC_DQBUF returned buffer " + std::to_string(b.index) + " of " + std::to_string(buffers_.size());
      return Grab::lost;
    }
    const int64_t monoNow = dev_.monotonicMicros();
    const int64_t wallNow = dev_.wallMicros();
    const std::size_t need = frameBytes_;
    Grab result = Grab::frame;
    if(b.flags & V4L2_BUF_FLAG_ERROR)
    {
      lastError_ = "the driver flagged buffer " + std::to_string(b.index) + " as corrupt";
      result = Grab::corrupt;
    }
    else if(b.bytesused < need)
    {
      lastError_ = "short frame: " + std::to_string(b.bytesused) + " of " + std::to_string(need) + " bytes";
      result = Grab::corrupt;
    }
    else
    {
      const uint8_t* src = static_cast<const uint8_t*>(buffers_[b.index].start);
      out.data.assign(src, src + need);
      out.width = width_;
      out.height = height_;
      out.stride = stride_;
      out.nv12 = nv12_;
      out.sequence = b.sequence;
      const int64_t stamp = int64_t(b.timestamp.tv_sec) * 1000000 + b.timestamp.tv_usec;
      out.driverTimestamp =
          (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC && stamp > 0 && stamp <= monoNow;
      out.utime = out.driverTimestamp ? monotonicToWall(stamp, monoNow, wallNow) : wallNow;
    }
    if(xioctl(VIDIOC_QBUF, &b) < 0)
    {
      lastError_ = "VIDIOC_QBUF: " + errnoText(errno);
      return Grab::lost;
    }
    return result;
  }
}

// ------------------------------------------------------------------------------------------------

V4l2Source::V4l2Source(V4l2Device& device, V4l2Settings settings, Report report)
  : dev_(device), s_(settings), capture_(device, std::move(settings)), report_(std::move(report)),
    backoffUs_(s_.backoffMinUs)
{
}

void V4l2Source::start()
{
  capture_.open();
  for(const std::string& w : capture_.warnings())
    report_(s_.path + ": " + w);
}

void V4l2Source::waitBackoff(const std::function<bool()>& stop)
{
  // in slices, so that a stop request ends the wait
  for(int64_t left = backoffUs_; left > 0 && !stop(); left -= 50000)
    dev_.sleepMicros(std::min<int64_t>(left, 50000));
  backoffUs_ = std::min(backoffUs_ * 2, s_.backoffMaxUs);
}

bool V4l2Source::next(V4l2Frame& out, const std::function<bool()>& stop)
{
  while(!stop())
  {
    if(!capture_.isOpen())
    {
      waitBackoff(stop);
      if(stop())
        return false;
      try
      {
        capture_.open();
        ++counters_.reopens;
        report_(s_.path + ": reopened (" + std::to_string(counters_.reopens) + " reopens so far)");
      }
      catch(const V4l2Error& e)
      {
        ++counters_.reopenFailures;
        report_(std::string("reopen failed: ") + e.what() + "; next try in " + std::to_string(backoffUs_ / 1000) + " ms");
        continue;
      }
    }
    switch(capture_.grab(out))
    {
      case V4l2Capture::Grab::frame:
        ++counters_.frames;
        backoffUs_ = s_.backoffMinUs;
        return true;
      case V4l2Capture::Grab::corrupt:
        ++counters_.corrupt;
        report_(s_.path + ": " + capture_.lastError() + " (skipped)");
        break;
      case V4l2Capture::Grab::interrupted:
        break;
      case V4l2Capture::Grab::stall:
        ++counters_.stalls;
        report_(s_.path + ": stalled, " + capture_.lastError() + " (stall " + std::to_string(counters_.stalls) +
                "); reopening");
        capture_.close();
        break;
      case V4l2Capture::Grab::lost:
        ++counters_.losses;
        report_(s_.path + ": device lost, " + capture_.lastError() + " (loss " + std::to_string(counters_.losses) +
                "); reopening");
        capture_.close();
        break;
    }
  }
  return false;
}
} // namespace eeball::camera
