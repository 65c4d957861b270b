#include "eeball/camera/V4l2Device.h"

#include <cerrno>
#include <ctime>

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

namespace eeball::camera
{
namespace
{
int64_t clockMicros(clockid_t clock)
{
  timespec ts{};
  clock_gettime(clock, &ts);
  return int64_t(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
} // namespace

int SystemV4l2Device::open(const std::string& path) { return ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC); }

int SystemV4l2Device::close(int fd) { return ::close(fd); }

int SystemV4l2Device::ioctl(int fd, unsigned long request, void* arg)
{
  int r;
  do
    r = ::ioctl(fd, request, arg);
  while(r == -1 && errno == EINTR);
  return r;
}

void* SystemV4l2Device::mmap(std::size_t length, int fd, off_t offset)
{
  return ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, offset);
}

int SystemV4l2Device::munmap(void* address, std::size_t length) { return ::munmap(address, length); }

int SystemV4l2Device::poll(int fd, int timeoutMs)
{
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeoutMs);
  if(r <= 0)
    return r;
  if(p.revents & (POLLERR | POLLHUP | POLLNVAL))
  {
    errno = EIO;
    return -1;
  }
  return 1;
}

int64_t SystemV4l2Device::monotonicMicros() { return clockMicros(CLOCK_MONOTONIC); }

int64_t SystemV4l2Device::wallMicros() { return clockMicros(CLOCK_REALTIME); }

void SystemV4l2Device::sleepMicros(int64_t us)
{
  if(us <= 0)
    return;
  timespec ts{time_t(us / 1000000), long(us % 1000000) * 1000};
  nanosleep(&ts, nullptr);  // a signal ends it early: the caller checks its stop flag
}
} // namespace eeball::camera
