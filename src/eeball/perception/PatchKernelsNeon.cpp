// The "neon" set of PatchExtractor::extractBox's kernels (PatchKernels.h), YUYV and NV12, compiled in
// AArch64 builds only. Each kernel is the SSSE3 one's algorithm with the AArch64 instructions that do the same:
// vqtbl1q_u8 is pshufb for the masks used here (an index of 16 or more, e.g. 0x80, gives 0), the
// widening multiply-adds give pmaddwd's int32 sums, vqmovun_s16 is packuswb's clamp to 0..255 and
// vst3q_u8 interleaves R, G, B. So every set gives the same bytes (frame_bench --check-patches).
#include <arm_neon.h>

#include <array>

#include "eeball/perception/PatchKernels.h"
#include "eeball/perception/PatchKernelTables.h"

namespace eeball::patch_kernels
{
namespace
{
constexpr int kSide = BallPatch::side;
using tables::kShift, tables::kHalf, tables::kCrToR, tables::kCrToG, tables::kCbToG, tables::kCbToB;
// the scalar samplers take the pixels a vector load would read past the row's end
using tables::sampleContiguousFrom, tables::sampleContiguousNv12From;

/// 16 int16 samples (0..255) as bytes
inline uint8x16_t bytes16(const int16_t* v) { return vcombine_u8(vqmovun_s16(vld1q_s16(v)), vqmovun_s16(vld1q_s16(v + 8))); }

void horizontalNeon(const int16_t* line, const PatchExtractor::LinearTable& t, int16_t* hor)
{
  const uint8x16_t first = bytes16(line), second = bytes16(line + 16);
  for(int h = 0; h < kSide; h += 16)
  {
    const uint8x16_t g0 = vorrq_u8(vqtbl1q_u8(first, vld1q_u8(t.lo0.data() + h)), vqtbl1q_u8(second, vld1q_u8(t.hi0.data() + h)));
    const uint8x16_t g1 = vorrq_u8(vqtbl1q_u8(first, vld1q_u8(t.lo1.data() + h)), vqtbl1q_u8(second, vld1q_u8(t.hi1.data() + h)));
    for(int q = 0; q < 2; ++q)  // 8 outputs: h + 8q ..
    {
      const int16x8_t s0 = vreinterpretq_s16_u16(vmovl_u8(q ? vget_high_u8(g0) : vget_low_u8(g0)));
      const int16x8_t s1 = vreinterpretq_s16_u16(vmovl_u8(q ? vget_high_u8(g1) : vget_low_u8(g1)));
      const int16x8_t w0 = vld1q_s16(t.a0.data() + h + 8 * q), w1 = vld1q_s16(t.a1.data() + h + 8 * q);
      const int32x4_t lo = vmlal_s16(vmull_s16(vget_low_s16(s0), vget_low_s16(w0)), vget_low_s16(s1), vget_low_s16(w1));
      const int32x4_t hi = vmlal_high_s16(vmull_high_s16(s0, w0), s1, w1);
      // >> 4 then to int16: the sums of two samples (0..255) by weights summing to 2048 fit
      vst1q_s16(hor + h + 8 * q, vcombine_s16(vshrn_n_s32(lo, 4), vshrn_n_s32(hi, 4)));
    }
  }
}

/// (v * c + kHalf) >> kShift for 8 lanes, to int16
inline int16x8_t scaled(int16x8_t v, int16_t c)
{
  const int32x4_t half = vdupq_n_s32(kHalf);
  const int32x4_t lo = vmlal_n_s16(half, vget_low_s16(v), c), hi = vmlal_high_n_s16(half, v, c);
  return vcombine_s16(vmovn_s32(vshrq_n_s32(lo, kShift)), vmovn_s32(vshrq_n_s32(hi, kShift)));
}

void convertRowNeon(const int16_t* y, const int16_t* cr, const int16_t* cb, uint8_t* out)
{
  const int16x8_t c128 = vdupq_n_s16(128);
  const int32x4_t half = vdupq_n_s32(kHalf);
  for(int k = 0; k < kSide; k += 16)
  {
    uint8x16x3_t rgb;
    uint8x8_t r[2], g[2], b[2];
    for(int q = 0; q < 2; ++q)
    {
      const int i = k + 8 * q;
      const int16x8_t Y = vld1q_s16(y + i);
      const int16x8_t vr = vsubq_s16(vld1q_s16(cr + i), c128), vb = vsubq_s16(vld1q_s16(cb + i), c128);
      // green: vb * kCbToG + vr * kCrToG + kHalf in one int32 sum, as the scalar kernel
      const int32x4_t glo = vmlal_n_s16(vmlal_n_s16(half, vget_low_s16(vb), kCbToG), vget_low_s16(vr), kCrToG);
      const int32x4_t ghi = vmlal_high_n_s16(vmlal_high_n_s16(half, vb, kCbToG), vr, kCrToG);
      const int16x8_t dg = vcombine_s16(vmovn_s32(vshrq_n_s32(glo, kShift)), vmovn_s32(vshrq_n_s32(ghi, kShift)));
      r[q] = vqmovun_s16(vaddq_s16(Y, scaled(vr, kCrToR)));
      g[q] = vqmovun_s16(vaddq_s16(Y, dg));
      b[q] = vqmovun_s16(vaddq_s16(Y, scaled(vb, kCbToB)));
    }
    rgb.val[0] = vcombine_u8(r[0], r[1]);
    rgb.val[1] = vcombine_u8(g[0], g[1]);
    rgb.val[2] = vcombine_u8(b[0], b[1]);
    vst3q_u8(out + 3 * k, rgb);
  }
}

/// 8 pixels at a time from the 32 bytes at their first pair, by table look-ups that also widen to
/// int16 (0x80 gives the zero high bytes); near the row's end as the scalar kernel.
void sampleContiguousNeon(const uint8_t* row, int rowBytes, int x0, int n, int16_t* y, int16_t* cr, int16_t* cb)
{
  // masks[parity][plane Y, V, U]: byte indices into the 32 bytes (two table registers)
  static constexpr auto masks = [] {
    std::array<std::array<std::array<uint8_t, 16>, 3>, 2> m{};
    for(int par = 0; par < 2; ++par)
      for(int k = 0; k < 8; ++k)
      {
        const int q = par + k;  // the pixel's index from the first pair's first pixel
        const int ofs[3] = {2 * q, 4 * (q >> 1) + 3, 4 * (q >> 1) + 1};
        for(int c = 0; c < 3; ++c)
        {
          m[par][c][2 * k] = static_cast<uint8_t>(ofs[c]);
          m[par][c][2 * k + 1] = 0x80;
        }
      }
    return m;
  }();
  int16_t* out[3] = {y, cr, cb};
  int i = 0;
  for(; i + 8 <= n; i += 8)
  {
    const int x = x0 + i, first = 4 * (x >> 1);
    if(first + 32 > rowBytes)
      break;
    const uint8x16x2_t v = {{vld1q_u8(row + first), vld1q_u8(row + first + 16)}};
    const auto& mk = masks[x & 1];
    for(int c = 0; c < 3; ++c)
      vst1q_s16(out[c] + i, vreinterpretq_s16_u8(vqtbl2q_u8(v, vld1q_u8(mk[c].data()))));
  }
  sampleContiguousFrom(row, x0, i, n, y, cr, cb);
}

void sampleGroupsNeon(const uint8_t* row, const SampleGroup* groups, int count, int16_t* y, int16_t* cr, int16_t* cb)
{
  for(int g = 0; g < count; ++g)
  {
    const SampleGroup& q = groups[g];
    if(!q.ok)
      continue;  // the caller's scalar loop
    const uint8x16_t v[3] = {vld1q_u8(row + q.first), vld1q_u8(row + q.first + 16), vld1q_u8(row + q.first + 32)};
    int16_t* out[3] = {y + 8 * g, cr + 8 * g, cb + 8 * g};
    for(int c = 0; c < 3; ++c)
    {
      uint8x16_t r = vdupq_n_u8(0);
      for(int b = 0; b < 3; ++b)
        r = vorrq_u8(r, vqtbl1q_u8(v[b], vld1q_u8(q.mask[c][b].data())));
      vst1q_s16(out[c], vreinterpretq_s16_u8(r));
    }
  }
}

using tables::kNv12ChromaMasks;

/// NV12, the steps of the SSSE3 kernel: 16 pixels (16 Y bytes widened; the chroma of pixels 0-7 and
/// 8-15 from the 16 UV bytes at their first pairs), then 8, then the rest as the scalar kernel; a step
/// whose loads would pass a row's width bytes stops.
void sampleContiguousNv12Neon(const uint8_t* yRow, const uint8_t* uvRow, int width, int x0, int n, int16_t* y,
                              int16_t* cr, int16_t* cb)
{
  int i = 0;
  for(; i + 16 <= n; i += 16)
  {
    const int x = x0 + i, first = x & ~1;
    if(x + 16 > width || first + 24 > width)
      break;
    const uint8x16_t Y = vld1q_u8(yRow + x);
    vst1q_s16(y + i, vreinterpretq_s16_u16(vmovl_u8(vget_low_u8(Y))));
    vst1q_s16(y + i + 8, vreinterpretq_s16_u16(vmovl_high_u8(Y)));
    const uint8x16_t a = vld1q_u8(uvRow + first), b = vld1q_u8(uvRow + first + 8);
    const uint8x16_t mv = vld1q_u8(kNv12ChromaMasks[x & 1][0].data()), mu = vld1q_u8(kNv12ChromaMasks[x & 1][1].data());
    vst1q_s16(cr + i, vreinterpretq_s16_u8(vqtbl1q_u8(a, mv)));
    vst1q_s16(cr + i + 8, vreinterpretq_s16_u8(vqtbl1q_u8(b, mv)));
    vst1q_s16(cb + i, vreinterpretq_s16_u8(vqtbl1q_u8(a, mu)));
    vst1q_s16(cb + i + 8, vreinterpretq_s16_u8(vqtbl1q_u8(b, mu)));
  }
  for(; i + 8 <= n; i += 8)
  {
    const int x = x0 + i, first = x & ~1;
    if(x + 8 > width || first + 16 > width)
      break;
    vst1q_s16(y + i, vreinterpretq_s16_u16(vmovl_u8(vld1_u8(yRow + x))));
    const uint8x16_t a = vld1q_u8(uvRow + first);
    vst1q_s16(cr + i, vreinterpretq_s16_u8(vqtbl1q_u8(a, vld1q_u8(kNv12ChromaMasks[x & 1][0].data()))));
    vst1q_s16(cb + i, vreinterpretq_s16_u8(vqtbl1q_u8(a, vld1q_u8(kNv12ChromaMasks[x & 1][1].data()))));
  }
  sampleContiguousNv12From(yRow, uvRow, x0, i, n, y, cr, cb);
}

/// NV12 groups: one 16-byte load of the Y row and one of the UV row, a look-up per plane
void sampleGroupsNv12Neon(const uint8_t* yRow, const uint8_t* uvRow, const SampleGroupNv12* groups, int count,
                          int16_t* y, int16_t* cr, int16_t* cb)
{
  for(int g = 0; g < count; ++g)
  {
    const SampleGroupNv12& q = groups[g];
    if(!q.ok)
      continue;  // the caller's scalar loop
    const uint8x16_t Y = vld1q_u8(yRow + q.yFirst), UV = vld1q_u8(uvRow + q.uvFirst);
    vst1q_s16(y + 8 * g, vreinterpretq_s16_u8(vqtbl1q_u8(Y, vld1q_u8(q.mask[0].data()))));
    vst1q_s16(cr + 8 * g, vreinterpretq_s16_u8(vqtbl1q_u8(UV, vld1q_u8(q.mask[1].data()))));
    vst1q_s16(cb + 8 * g, vreinterpretq_s16_u8(vqtbl1q_u8(UV, vld1q_u8(q.mask[2].data()))));
  }
}
}  // namespace

KernelSet neonKernelSet()
{
  KernelSet k{};
  k.name = "neon";
  k.sampleContiguous = sampleContiguousNeon;
  k.sampleGroups = sampleGroupsNeon;
  k.horizontalPass = horizontalNeon;
  k.convertRow = convertRowNeon;
  k.sampleContiguousNv12 = sampleContiguousNv12Neon;
  k.sampleGroupsNv12 = sampleGroupsNv12Neon;
  return k;
}
}  // namespace eeball::patch_kernels
