#pragma once
// Steady-clock timing in microseconds.
#include <chrono>
#include <cstdint>

namespace eeball::framework
{
inline int64_t steadyMicros()
{
  using namespace std::chrono;
  return duration_cast<microseconds>(steady_clock::now().time_since_epoch()).count();
}

inline int64_t wallMicros()
{
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

class Stopwatch
{
public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void restart() { start_ = std::chrono::steady_clock::now(); }
  /// Elapsed time in microseconds (fractional).
  double elapsedMicros() const
  {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start_).count();
  }
private:
  std::chrono::steady_clock::time_point start_;
};
} // namespace eeball::framework
