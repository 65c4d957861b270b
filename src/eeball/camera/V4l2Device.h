#pragma once
// The operating-system calls a V4L2 capture needs, behind one interface: SystemV4l2Device makes
// the real calls (open, ioctl, mmap, poll, clock_gettime, nanosleep); the tests put a fake device
// behind it (test/camera/FakeV4l2Device.h) that negotiates formats, queues buffers, stalls and
// disappears on cue. Every call reports errors as the system does: -1 (or MAP_FAILED) and errno.
#include <cstddef>
#include <cstdint>
#include <string>

#include <sys/types.h>

namespace eeball::camera
{
class V4l2Device
{
public:
  virtual ~V4l2Device() = default;
  /// open(path, O_RDWR | O_NONBLOCK): a descriptor, or -1 and errno (ENOENT: no such device).
  virtual int open(const std::string& path) = 0;
  virtual int close(int fd) = 0;
  /// ioctl(fd, request, arg): 0, or -1 and errno.
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  /// mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, offset), MAP_FAILED on error.
  virtual void* mmap(std::size_t length, int fd, off_t offset) = 0;
  virtual int munmap(void* address, std::size_t length) = 0;
  /// Waits until a buffer can be dequeued: 1 readable, 0 timeout, -1 and errno (EINTR: a signal;
  /// EIO: the descriptor reports POLLERR / POLLHUP / POLLNVAL, the device is gone or not streaming).
  virtual int poll(int fd, int timeoutMs) = 0;
  /// CLOCK_MONOTONIC (the clock of V4L2 driver timestamps) and CLOCK_REALTIME, microseconds.
  virtual int64_t monotonicMicros() = 0;
  virtual int64_t wallMicros() = 0;
  virtual void sleepMicros(int64_t us) = 0;
};

/// The real system calls.
class SystemV4l2Device : public V4l2Device
{
public:
  int open(const std::string& path) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* arg) override;
  void* mmap(std::size_t length, int fd, off_t offset) override;
  int munmap(void* address, std::size_t length) override;
  int poll(int fd, int timeoutMs) override;
  int64_t monotonicMicros() override;
  int64_t wallMicros() override;
  void sleepMicros(int64_t us) override;
};
} // namespace eeball::camera
