#pragma once
// Reading a buffer once, in address order, so that it is in the cache before code that reads it in
// another order (by columns, by patches) needs it: there every cache line is a miss of its own that no
// hardware prefetcher predicts, in order the hardware streams the lines at memory bandwidth.
#include <cstddef>
#include <cstdint>

namespace eeball
{
/// Loads one byte of every cache line of [p, p + n).
inline void readThrough(const uint8_t* p, std::size_t n)
{
  uint8_t acc = 0;
  for(std::size_t i = 0; i < n; i += 64)
    acc ^= p[i];
  if(n)
    acc ^= p[n - 1];  // the last line, where [p, p + n) does not start on a line
#if defined(__GNUC__)
  __asm__ volatile("" : : "r"(acc));  // the loads are the point: keep them
#else
  static volatile uint8_t sink;
  sink = acc;
#endif
}
}  // namespace eeball
