#pragma once
// What every SIMD set of the patch kernels shares (PatchKernels.cpp for x86, PatchKernelsNeon.cpp
// for AArch64): the constants and the scalar samplers the vector steps hand their last pixels to.
// No intrinsics here, so both compile it.
#include <array>
#include <cstdint>

namespace eeball::patch_kernels::tables
{
/// OpenCV's YCrCb2RGB_i<uchar> fixed-point coefficients (yuv_shift 14: CR2RI, CR2GI, CB2GI, CB2BI),
/// shared by every convert row.
constexpr int kShift = 14, kHalf = 1 << (kShift - 1);
constexpr int16_t kCrToR = 22987, kCrToG = -11698, kCbToG = -5636, kCbToB = 29049;

/// NV12 chroma byte shuffles for 8 pixels from pixel x, [x & 1][V, U]: pixel k's pair is pair
/// ((x & 1) + k) >> 1 from x's, its U at twice that, V one after; the high bytes 0 (index 0x80:
/// pshufb and vqtbl1q_u8 both give 0 for it).
constexpr auto kNv12ChromaMasks = [] {
  std::array<std::array<std::array<uint8_t, 16>, 2>, 2> m{};
  for(int par = 0; par < 2; ++par)
    for(int k = 0; k < 8; ++k)
    {
      const int pair = (par + k) >> 1;
      m[par][0][2 * k] = static_cast<uint8_t>(2 * pair + 1);
      m[par][1][2 * k] = static_cast<uint8_t>(2 * pair);
      m[par][0][2 * k + 1] = m[par][1][2 * k + 1] = 0x80;
    }
  return m;
}();

/// YUYV's reference sampler from sample i = from on (a row's pixels x0 + i): Y, and U V of the pixel's pair.
inline void sampleContiguousFrom(const uint8_t* row, int x0, int from, int n, int16_t* y, int16_t* cr, int16_t* cb)
{
  for(int i = from; i < n; ++i)
  {
    const int x = x0 + i;
    const uint8_t* q = row + 4 * (x >> 1);
    y[i] = row[2 * x];
    cb[i] = q[1];
    cr[i] = q[3];
  }
}

/// NV12's reference sampler from sample i = from on: Y from the Y row, U V from the pair of the
/// pixel's 2 x 2 block.
inline void sampleContiguousNv12From(const uint8_t* yRow, const uint8_t* uvRow, int x0, int from, int n, int16_t* y,
                                     int16_t* cr, int16_t* cb)
{
  for(int i = from; i < n; ++i)
  {
    const int x = x0 + i;
    const uint8_t* q = uvRow + (x & ~1);
    y[i] = yRow[x];
    cb[i] = q[0];
    cr[i] = q[1];
  }
}
} // namespace eeball::patch_kernels::tables
