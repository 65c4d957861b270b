#pragma once
// The AArch64 pieces of the CNN kernels (included by Kernels.h only, so only by Level_neon.cpp and
// its kernel test): the vector type of the neon level. Advanced SIMD is part of every AArch64 CPU:
// 32 registers of 4 floats, fused multiply-add (vfmaq_f32, one rounding as x86's FMA), de-interleaving
// loads (vld3q_u8 splits a patch row's RGB bytes into three channel vectors).
#include <arm_neon.h>
#include <cstdint>

#include "Layout.h"

namespace eeball::cnn::kernels
{
/// 4-wide NEON with FMA. The operations are those of VSse (VectorsX86.h); the lane shuffles the
/// kernels use by their SSE immediates are the AArch64 zips and unzips that move the same lanes.
struct VNeon
{
  using T = float32x4_t;
  static constexpr int W = 4;
  static EEB_INLINE T zero() { return vdupq_n_f32(0.f); }
  static EEB_INLINE T set1(float v) { return vdupq_n_f32(v); }
  static EEB_INLINE T load(const float* p) { return vld1q_f32(p); }
  static EEB_INLINE T loadu(const float* p) { return vld1q_f32(p); }
  static EEB_INLINE T bcast(const float* p) { return vld1q_dup_f32(p); }
  static EEB_INLINE T bcast4(const float* p) { return vld1q_f32(p); }
  /// base[c] in every lane (ld1r: a load port, no shuffle)
  static EEB_INLINE T bcastC(const float* base, int c) { return vld1q_dup_f32(base + c); }
  static EEB_INLINE void store(float* p, T v) { vst1q_f32(p, v); }
  /// a * b + c, rounded once
  static EEB_INLINE T fma(T a, T b, T c) { return vfmaq_f32(c, a, b); }
  static EEB_INLINE T max(T a, T b) { return vmaxq_f32(a, b); }
  static EEB_INLINE T mul(T a, T b) { return vmulq_f32(a, b); }
  static EEB_INLINE T add(T a, T b) { return vaddq_f32(a, b); }
  static EEB_INLINE T leaky(T x, T alpha) { return vmaxq_f32(x, vmulq_f32(x, alpha)); } // 0 <= alpha <= 1
  /// _mm_unpacklo_ps / _mm_unpackhi_ps: a0 b0 a1 b1 / a2 b2 a3 b3
  static EEB_INLINE T unpacklo(T a, T b) { return vzip1q_f32(a, b); }
  static EEB_INLINE T unpackhi(T a, T b) { return vzip2q_f32(a, b); }
  /// _mm_shuffle_ps(a, b, IMM) for the immediates the kernels use
  template <int IMM>
  static EEB_INLINE T shuffle(T a, T b)
  {
    static_assert(IMM == 0x44 || IMM == 0xEE || IMM == 0x88 || IMM == 0xDD, "VNeon::shuffle: immediate not provided");
    if constexpr(IMM == 0x44) // a0 a1 b0 b1
      return vreinterpretq_f32_f64(vzip1q_f64(vreinterpretq_f64_f32(a), vreinterpretq_f64_f32(b)));
    else if constexpr(IMM == 0xEE) // a2 a3 b2 b3
      return vreinterpretq_f32_f64(vzip2q_f64(vreinterpretq_f64_f32(a), vreinterpretq_f64_f32(b)));
    else if constexpr(IMM == 0x88) // a0 a2 b0 b2
      return vuzp1q_f32(a, b);
    else // 0xDD: a1 a3 b1 b3
      return vuzp2q_f32(a, b);
  }
  /// (v0 + v2) + (v1 + v3), the order of VSse::hsum
  static EEB_INLINE float hsum(T v)
  {
    const T s = vaddq_f32(v, vextq_f32(v, v, 2));
    return vgetq_lane_f32(s, 0) + vgetq_lane_f32(s, 1);
  }

  // ---- the level-specific steps of the generic kernels (Kernels.h)
  /// Accumulators pointwise() keeps in flight. A Cortex-A78 has two 128-bit FMA pipes with a 4-cycle
  /// latency: 8 independent chains keep both busy; 16 (of 32 registers, the weights and the broadcast
  /// fit beside them) also cover the loads' latency.
  static constexpr int kPointwiseAcc = 16;
  /// Part 0 or 1 of row r of the input conversion (half row `part`, 16 pixels, 48 bytes): vld3q_u8
  /// de-interleaves the RGB bytes, vuzp splits each channel into even and odd columns, vmovl widens,
  /// layout detail::Buffers::x.
  static EEB_INLINE void convertRowPart(const std::uint8_t* patch, float* x, int r, int part)
  {
    float* dst = x + r * detail::kXRowStride + 8 * part;
    const uint8x16x3_t rgb = vld3q_u8(patch + r * 96 + part * 48);
    EEB_UNROLL
    for(int c = 0; c < 3; ++c)
    {
      const uint8x8x2_t eo = vuzp_u8(vget_low_u8(rgb.val[c]), vget_high_u8(rgb.val[c])); // even, odd columns
      const uint16x8_t e = vmovl_u8(eo.val[0]), o = vmovl_u8(eo.val[1]);
      float* pe = dst + c * detail::kXPlane + detail::kXPlaneE;
      float* po = dst + c * detail::kXPlane + detail::kXPlaneO;
      vst1q_f32(pe, vcvtq_f32_u32(vmovl_u16(vget_low_u16(e))));
      vst1q_f32(pe + 4, vcvtq_f32_u32(vmovl_high_u16(e)));
      vst1q_f32(po, vcvtq_f32_u32(vmovl_u16(vget_low_u16(o))));
      vst1q_f32(po + 4, vcvtq_f32_u32(vmovl_high_u16(o)));
    }
  }
  /// natural column order -> the feature lane order (Layout.h laneToX): the same for 4 lanes
  static EEB_INLINE T toFeatureLanes(T v) { return v; }
  /// the exit's 2x2 max pool across columns: lanes 2k and 2k+1 are horizontal neighbours
  static EEB_INLINE T poolPairs(T v0, T v1) { return vmaxq_f32(vuzp1q_f32(v0, v1), vuzp2q_f32(v0, v1)); }
};
} // namespace eeball::cnn::kernels
