#pragma once
// The constants every SIMD set of the patch kernels shares (PatchKernels.cpp for x86,
// PatchKernelsNeon.cpp for AArch64): no intrinsics here, so both compile it.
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
} // namespace eeball::patch_kernels::tables
