#pragma once
// SIMD kernels, templated on the vector type and on every layer shape (unrolled at compile
// time, no run-time graph). Included only by translation units compiled for one level
// (Level_sse42.cpp with -march=silvermont, Level_avx2.cpp with -mavx2 -mfma, Level_neon.cpp on
// AArch64) and by the kernel tests compiled the same way. No std:: inline code is used here, so no
// SIMD-compiled copy of a shared inline function can leak into baseline code. The intrinsics live in
// the vector types of the target's own header (VectorsX86.h, VectorsNeon.h); this file has none.
#include <cstdint>

#include "Layout.h"

#define EEB_INLINE inline __attribute__((always_inline))
#define EEB_UNROLL _Pragma("GCC unroll 16")

namespace eeball::cnn::kernels
{
/// Pixels per block of a kernel that keeps vectorsPerPixel accumulators per pixel: the largest power of
/// two (<= 8, dividing the pixel count) with at most maxAcc accumulators in flight.
constexpr int pixelBlock(int vectorsPerPixel, int pixels, int maxAcc = 8)
{
  int pb = 1;
  while(pb * 2 * vectorsPerPixel <= maxAcc && pixels % (pb * 2) == 0 && pb < 8)
    pb *= 2;
  return pb;
}
} // namespace eeball::cnn::kernels

#if defined(__aarch64__)
#include "VectorsNeon.h"
#elif defined(__x86_64__) || defined(__i386__)
#include "VectorsX86.h"
#else
#error "Kernels.h: no vector types for this architecture (the scalar level needs none of this file)"
#endif

namespace eeball::cnn::kernels
{
/// Part 0 or 1 of row r of the conversion (the unit of the kernels' fill hooks): 4-wide: half row
/// `part`; 8-wide: the whole row in part 0.
template <class V>
EEB_INLINE void convertRowPart(const std::uint8_t* patch, float* x, int r, int part)
{
  V::convertRowPart(patch, x, r, part);
}

/// Rows [r0, r1) of the conversion.
template <class V>
EEB_INLINE void convertInputRows(const std::uint8_t* patch, float* x, int r0, int r1)
{
  for(int r = r0; r < r1; ++r)
    EEB_UNROLL
    for(int h = 0; h < 2; ++h)
      convertRowPart<V>(patch, x, r, h);
}

/// uint8 RGB 32x32 HWC -> float, layout detail::Buffers::x.
template <class V>
EEB_INLINE void convertInput(const std::uint8_t* patch, float* x)
{
  convertInputRows<V>(patch, x, 0, 32);
}

/// The default of the kernels' fill hooks: no work to interleave.
struct NoFill
{
  EEB_INLINE void operator()(int) const {}
};

// ---------------------------------------------------------------- first depthwise (planar, row pairs)
/// Depthwise 3x3 s2 on the converted input, output rows y and y + 1 (y even) of the three channels.
/// w: [3 channels][9 taps]. t1: planar [16 y][3 c][16 x]. Two rows per pass: each weight is loaded
/// once for both, and their shared input row once. fill(c) runs after channel c: shuffle-port work
/// placed between the FMA blocks, close enough for the scheduler to overlap the two.
template <class V, class Fill = NoFill>
EEB_INLINE void depthwiseInputRows(const float* x, const float* w, float* t1, int y, Fill fill = {})
{
  constexpr int NV = 16 / V::W, PB = NV > 2 ? 2 : NV; // vectors per row, in flight per row
  EEB_UNROLL
  for(int c = 0; c < 3; ++c)
  {
    typename V::T wt[9];
    EEB_UNROLL
    for(int tap = 0; tap < 9; ++tap)
      wt[tap] = V::bcast(w + c * 9 + tap);
    EEB_UNROLL
    for(int v0 = 0; v0 < NV; v0 += PB)
    {
      typename V::T acc[2][PB];
      EEB_UNROLL
      for(int b = 0; b < PB; ++b)
        acc[0][b] = acc[1][b] = V::zero();
      EEB_UNROLL
      for(int ir = 0; ir < 5; ++ir) // input rows 2y .. 2y+4: dy = ir for row y, ir - 2 for row y + 1
      {
        const float* plane = x + (2 * y + ir) * detail::kXRowStride + c * detail::kXPlane;
        EEB_UNROLL
        for(int b = 0; b < PB; ++b)
        {
          const int j = (v0 + b) * V::W; // first output column of this vector
          const typename V::T e = V::load(plane + detail::kXPlaneE + j), o = V::load(plane + detail::kXPlaneO + j),
                              e1 = V::loadu(plane + detail::kXPlaneE + j + 1);
          EEB_UNROLL
          for(int k = 0; k < 2; ++k)
          {
            const int dy = ir - 2 * k;
            if(dy < 0 || dy > 2)
              continue;
            acc[k][b] = V::fma(e, wt[dy * 3], acc[k][b]);
            acc[k][b] = V::fma(o, wt[dy * 3 + 1], acc[k][b]);
            acc[k][b] = V::fma(e1, wt[dy * 3 + 2], acc[k][b]);
          }
        }
      }
      EEB_UNROLL
      for(int k = 0; k < 2; ++k)
        EEB_UNROLL
        for(int b = 0; b < PB; ++b)
          V::store(t1 + ((y + k) * 3 + c) * 16 + (v0 + b) * V::W, acc[k][b]);
    }
    fill(c);
  }
}

/// Depthwise 3x3 s2 on the converted input, all 16 output rows.
template <class V>
EEB_INLINE void depthwiseInput(const float* x, const float* w, float* t1)
{
  for(int y = 0; y < 16; y += 2)
    depthwiseInputRows<V>(x, w, t1, y);
}

// ---------------------------------------------------------------- depthwise 3x3 stride 2
/// in: [(HI+1)][(HI+1)][CS] channels-last with zero last row/col; w: [9][CIN*DM] engine order;
/// out: [(HI/2)^2][CIN*DM] engine order d = (q*DM+m)*4+l.
template <class V, int HI, int CIN, int CS, int DM>
EEB_INLINE void depthwise(const float* in, const float* w, float* out, int pBegin = 0, int pEnd = (HI / 2) * (HI / 2))
{
  static_assert(CIN % 4 == 0 && (DM * 4) % V::W == 0, "depthwise: chunks of 4 channels must fill vectors");
  constexpr int HO = HI / 2, NPIX = HO * HO, ND = CIN * DM, NQ = CIN / 4, KQ = DM * 4 / V::W;
  constexpr int PB = pixelBlock(KQ, NPIX);
  for(int p0 = pBegin; p0 < pEnd; p0 += PB)
    EEB_UNROLL
    for(int q = 0; q < NQ; ++q)
    {
      typename V::T acc[PB][KQ];
      EEB_UNROLL
      for(int b = 0; b < PB; ++b)
        EEB_UNROLL
        for(int k = 0; k < KQ; ++k)
          acc[b][k] = V::zero();
      EEB_UNROLL
      for(int tap = 0; tap < 9; ++tap)
      {
        const int dy = tap / 3, dx = tap % 3;
        EEB_UNROLL
        for(int b = 0; b < PB; ++b)
        {
          const int p = p0 + b, y = p / HO, xo = p % HO;
          const typename V::T xin = V::bcast4(in + ((2 * y + dy) * (HI + 1) + 2 * xo + dx) * CS + 4 * q);
          EEB_UNROLL
          for(int k = 0; k < KQ; ++k)
            acc[b][k] = V::fma(xin, V::load(w + tap * ND + (q * KQ + k) * V::W), acc[b][k]);
        }
      }
      EEB_UNROLL
      for(int b = 0; b < PB; ++b)
        EEB_UNROLL
        for(int k = 0; k < KQ; ++k)
          V::store(out + (p0 + b) * ND + (q * KQ + k) * V::W, acc[b][k]);
    }
}

// ---------------------------------------------------------------- 1x1 convolution + bias + LeakyReLU
/// NPIX pixels of a PW-wide image; in: [NPIX][IN_STRIDE] (CIN used); w: [CIN][WS] (COUT used, padded
/// with zeros to the vector width); b: [>= COUT rounded up]; out pixel p at
/// ((p/PW)*OUT_ROWPIX + p%PW)*OUT_STRIDE, COUT rounded up to the vector width lanes written.
/// [pBegin, pEnd): the pixels computed (multiples of the pixel block; default all).
template <class V, int NPIX, int PW, int CIN, int IN_STRIDE, int COUT, int WS, int OUT_STRIDE, int OUT_ROWPIX>
EEB_INLINE void pointwise(const float* in, const float* w, const float* bias, float alpha, float* out,
                          int pBegin = 0, int pEnd = NPIX)
{
  constexpr int NV = (COUT + V::W - 1) / V::W;
  static_assert(NV * V::W <= WS && NV * V::W <= OUT_STRIDE, "pointwise: padded widths");
  static_assert(IN_STRIDE % 4 == 0 && WS % 4 == 0 && OUT_STRIDE % 4 == 0, "pointwise: 16-byte aligned rows");
  // accumulators in flight: the vector type's choice (its register count, FMA or mul + add)
  constexpr int PB = pixelBlock(NV, NPIX, V::kPointwiseAcc);
  static_assert(NPIX % PB == 0, "pointwise: pixel block");
  const typename V::T a = V::set1(alpha);
  for(int p0 = pBegin; p0 < pEnd; p0 += PB)
  {
    typename V::T acc[PB][NV];
    EEB_UNROLL
    for(int k = 0; k < NV; ++k)
    {
      const typename V::T bk = V::load(bias + k * V::W);
      EEB_UNROLL
      for(int b = 0; b < PB; ++b)
        acc[b][k] = bk;
    }
    EEB_UNROLL
    for(int c = 0; c < CIN; ++c)
    {
      typename V::T wk[NV];
      EEB_UNROLL
      for(int k = 0; k < NV; ++k)
        wk[k] = V::load(w + c * WS + k * V::W);
      EEB_UNROLL
      for(int b = 0; b < PB; ++b)
      {
        const typename V::T xb = V::bcastC(in + (p0 + b) * IN_STRIDE, c);
        EEB_UNROLL
        for(int k = 0; k < NV; ++k)
          acc[b][k] = V::fma(xb, wk[k], acc[b][k]);
      }
    }
    EEB_UNROLL
    for(int b = 0; b < PB; ++b)
    {
      const int p = p0 + b;
      float* o = out + ((p / PW) * OUT_ROWPIX + p % PW) * OUT_STRIDE;
      EEB_UNROLL
      for(int k = 0; k < NV; ++k)
        V::store(o + k * V::W, V::leaky(acc[b][k], a));
    }
  }
}

// ---------------------------------------------------------------- sep1 pointwise (planar out)
/// t1 row y (planar [3][16]) -> 1x1 conv 3->8 + bias, pixel-vectorised, written as planar feature
/// blocks (Layout.h featureOffset) BEFORE the LeakyReLU: its consumers apply it (exitRows after the
/// max pool, where it is monotonic and so commutes; conv1Planar on load), which keeps 2 of every 5
/// vector operations of this layer out of stage 1. wb: [32][8] pre-broadcast: weight (c, o) at row
/// c*8+o (c < 3), bias o at row 24+o.
template <class V, class Fill = NoFill>
EEB_INLINE void pointwiseInputPlanarRow(const float* t1, const float* wb, float* f, int y, Fill fill = {})
{
  constexpr int W = V::W, NB = 16 / W, XB = NB > 2 ? 2 : NB; // blocks per pass share the weight loads
  EEB_UNROLL
  for(int xb0 = 0; xb0 < NB; xb0 += XB)
  {
    typename V::T r[XB], g[XB], b[XB];
    EEB_UNROLL
    for(int k = 0; k < XB; ++k)
    {
      const float* src = t1 + y * 48 + (xb0 + k) * W;
      r[k] = V::load(src);
      g[k] = V::load(src + 16);
      b[k] = V::load(src + 32);
      // natural column order -> the feature lane order (Layout.h laneToX; 8 lanes: 0 2 4 6 1 3 5 7)
      r[k] = V::toFeatureLanes(r[k]);
      g[k] = V::toFeatureLanes(g[k]);
      b[k] = V::toFeatureLanes(b[k]);
    }
    EEB_UNROLL
    for(int o = 0; o < 8; ++o)
    {
      const typename V::T wr = V::load(wb + o * 8), wg = V::load(wb + (8 + o) * 8), wbl = V::load(wb + (16 + o) * 8),
                          bias = V::load(wb + (24 + o) * 8);
      EEB_UNROLL
      for(int k = 0; k < XB; ++k)
      {
        typename V::T acc = V::fma(r[k], wr, bias);
        acc = V::fma(g[k], wg, acc);
        acc = V::fma(b[k], wbl, acc);
        V::store(f + ((y * NB + xb0 + k) * 8 + o) * W, acc);
      }
      if(o % 4 == 3)
        fill(o / 4); // see depthwiseInputRows
    }
  }
}

/// t1 (planar [16][3][16]) -> the pre-activation planar features, all rows.
template <class V>
EEB_INLINE void pointwiseInputPlanar(const float* t1, const float* wb, float* f)
{
  for(int y = 0; y < 16; ++y)
    pointwiseInputPlanarRow<V>(t1, wb, f, y);
}

// ---------------------------------------------------------------- exit head (planar features)
/// Exit contributions of the pooled rows [y0, y1) (feature rows 2*y0 .. 2*y1-1), accumulated into acc[4].
/// The features are pre-activation: LeakyReLU is monotonic, so it is applied to the pooled maxima.
template <class V>
EEB_INLINE void exitRows(const float* f, const float* ewp, float alpha, typename V::T* acc, int y0, int y1)
{
  constexpr int W = V::W, NB = 16 / W;
  const typename V::T a = V::set1(alpha);
  for(int y = y0; y < y1; ++y)
    EEB_UNROLL
    for(int xb = 0; xb < NB; ++xb)
      EEB_UNROLL
      for(int c = 0; c < 8; c += 2) // two channels per vector: no lane wasted
      {
        const float* r0 = f + (((2 * y) * NB + xb) * 8 + c) * W;
        const float* r1 = f + (((2 * y + 1) * NB + xb) * 8 + c) * W;
        const typename V::T v0 = V::max(V::load(r0), V::load(r1)), v1 = V::max(V::load(r0 + W), V::load(r1 + W));
        const typename V::T m = V::poolPairs(v0, v1); // the max of horizontal neighbours (Layout.h laneToX)
        acc[(c / 2) & 3] = V::fma(V::leaky(m, a), V::load(ewp + ((y * NB + xb) * 4 + c / 2) * W), acc[(c / 2) & 3]);
      }
}

/// 2x2 max pool of the planar pre-activation features, LeakyReLU, dot with the exit weights:
/// W = 8: ewp [8 y][2 xb][4 c-pair][2 c][4] (pooled columns xb*4..+3 of channels c, c+1);
/// W = 4: ewp [8 y][4 xb][4 c-pair][2 c][2] (pooled columns xb*2, xb*2+1).
template <class V>
EEB_INLINE float exitLogitPlanar(const float* f, const float* ewp, float alpha, float bias)
{
  typename V::T acc[4] = {V::zero(), V::zero(), V::zero(), V::zero()};
  exitRows<V>(f, ewp, alpha, acc, 0, 8);
  return V::hsum(V::add(V::add(acc[0], acc[1]), V::add(acc[2], acc[3]))) + bias;
}

// ---------------------------------------------------------------- conv1 on planar features
/// LeakyReLU of the pre-activation planar features (sep1's, deferred to here), then 1x1 conv 8->4 + bias
/// + LeakyReLU, pixel-vectorised; output NHWC
/// [17][17][4] (zero last row/col for the next stride-2 depthwise). wb: [36][8] pre-broadcast:
/// weight (c, k) at row c*4+k, bias k at row 32+k.
template <class V>
EEB_INLINE void conv1Planar(const float* f, const float* wb, float alpha, float* g, int yBegin = 0, int yEnd = 16)
{
  constexpr int W = V::W, NB = 16 / W, PPV = W / 4;
  const typename V::T a = V::set1(alpha);
  for(int blk = yBegin * NB; blk < yEnd * NB; ++blk)
  {
    const float* src = f + blk * 8 * W;
    typename V::T x[8];
    EEB_UNROLL
    for(int c = 0; c < 8; ++c)
      x[c] = V::leaky(V::load(src + c * W), a);
    typename V::T o[4];
    EEB_UNROLL
    for(int k = 0; k < 4; ++k)
    {
      typename V::T acc0 = V::fma(x[0], V::load(wb + k * 8), V::load(wb + (32 + k) * 8));
      typename V::T acc1 = V::mul(x[1], V::load(wb + (4 + k) * 8));
      EEB_UNROLL
      for(int c = 2; c < 8; c += 2)
      {
        acc0 = V::fma(x[c], V::load(wb + (c * 4 + k) * 8), acc0);
        acc1 = V::fma(x[c + 1], V::load(wb + ((c + 1) * 4 + k) * 8), acc1);
      }
      o[k] = V::leaky(V::add(acc0, acc1), a);
    }
    const typename V::T p = V::unpacklo(o[0], o[1]), q = V::unpacklo(o[2], o[3]), r = V::unpackhi(o[0], o[1]),
                        s = V::unpackhi(o[2], o[3]);
    const int y = blk / NB, x0 = (blk % NB) * W;
    float* dst = g + (y * 17 + x0) * 4;
    V::store(dst, V::template shuffle<0x44>(p, q));
    V::store(dst + PPV * 4, V::template shuffle<0xEE>(p, q));
    V::store(dst + 2 * PPV * 4, V::template shuffle<0x44>(r, s));
    V::store(dst + 3 * PPV * 4, V::template shuffle<0xEE>(r, s));
  }
}

// ---------------------------------------------------------------- final dense 64 -> 3
template <class V4>
EEB_INLINE void denseHead(const float* in, const float* w, const float* b, float* out4)
{
  typename V4::T acc0 = V4::load(b), acc1 = V4::zero();
  EEB_UNROLL
  for(int i = 0; i < 64; i += 2)
  {
    acc0 = V4::fma(V4::bcast(in + i), V4::load(w + i * 4), acc0);
    acc1 = V4::fma(V4::bcast(in + i + 1), V4::load(w + (i + 1) * 4), acc1);
  }
  V4::store(out4, V4::add(acc0, acc1));
}

// ---------------------------------------------------------------- the network
/// Stage 1's features into B.f; with EXIT, then the exit logit. (The exit rows interleaved into the
/// row loop, each pooled row once its two feature rows exist, measured slower: docs/cnn.md.)
/// f: where the features go (the scratch's own buffer for one patch, a slot of a batch otherwise; 32-byte
/// aligned, kFeatureFloats floats).
template <class V, class V4, bool EXIT>
EEB_INLINE float features(const detail::Packed& P, const std::uint8_t* patch, detail::Buffers& B, float* f)
{
  // Row-interleaved so the shuffle-port-bound conversion overlaps the FMA-bound convolution. The rows a
  // row pair converts are first read two row pairs later (no store-forwarding stalls on the unaligned
  // E+1 loads). 8-wide: the 4 rows are spread over the row pair's FMA blocks through the fill hooks
  // (slots 0, 2, 4, 6: after the depthwise's channels 0 and 2 and after each pointwise row); the
  // 4-wide level measured faster with them in one block.
  constexpr bool kSpread = V::W == 8;
  convertInputRows<V>(patch, B.x, 0, 9);
  for(int y = 0; y < 16; y += 2)
  {
    const int r0 = 2 * y + 9; // this row pair converts input rows r0 .. r0 + 3 (< 32)
    if(!kSpread && y < 12)
      convertInputRows<V>(patch, B.x, r0, r0 + 4 > 32 ? 32 : r0 + 4);
    const auto fill = [&](int k) {
      const int r = r0 + k / 2;
      if(kSpread && r < 32)
        convertRowPart<V>(patch, B.x, r, k % 2);
    };
    depthwiseInputRows<V>(B.x, &P.l1dw[0][0], B.t1, y, fill);
    pointwiseInputPlanarRow<V>(B.t1, &P.l1pwB[0][0], f, y, [&](int k) { fill(3 + k); });
    pointwiseInputPlanarRow<V>(B.t1, &P.l1pwB[0][0], f, y + 1, [&](int k) { fill(5 + k); });
    fill(7);
  }
  if constexpr(EXIT)
    return exitLogitPlanar<V>(f, V::W == 8 ? P.ew8 : P.ew4, P.alpha, P.exitBias);
  return 0.f;
}

/// f: the features stage 1 left (the scratch's own buffer or a batch slot).
template <class V, class V4>
EEB_INLINE void stage2(const detail::Packed& P, const float* f, detail::Buffers& B, float* out4)
{
  conv1Planar<V>(f, &P.c1wB[0][0], P.alpha, B.g);
  depthwise<V, 16, 4, 4, 2>(B.g, &P.s2dw[0][0], B.t2);
  pointwise<V, 64, 8, 8, 8, 16, 16, 16, 8>(B.t2, &P.s2pw[0][0], P.s2b, P.alpha, B.h);
  pointwise<V, 64, 8, 16, 16, 8, 8, 8, 9>(B.h, &P.c2w[0][0], P.c2b, P.alpha, B.c3);
  depthwise<V, 8, 8, 8, 4>(B.c3, &P.s3dw[0][0], B.t3);
#if defined(__AVX2__) && defined(__FMA__)
  if constexpr(V::W == 8) // 20 and 12 outputs: 2 and 1 full vectors + 4 (4-wide levels: no padding anyway)
  {
    pointwiseHalfTail<16, 4, 32, 32, 2, 24, 24, 4>(B.t3, &P.s3pw[0][0], P.s3b, &P.s3pwT[0][0], P.s3bT, P.alpha, B.m);
    pointwiseHalfTail<16, 4, 20, 24, 1, 16, 16, 5>(B.m, &P.c3w[0][0], P.c3b, &P.c3wT[0][0], P.c3bT, P.alpha, B.c4);
  }
  else
#endif
  {
    pointwise<V, 16, 4, 32, 32, 20, 24, 24, 4>(B.t3, &P.s3pw[0][0], P.s3b, P.alpha, B.m);
    pointwise<V, 16, 4, 20, 24, 12, 16, 16, 5>(B.m, &P.c3w[0][0], P.c3b, P.alpha, B.c4);
  }
  depthwise<V, 4, 12, 16, 8>(B.c4, &P.s4dw[0][0], B.t4);
  pointwise<V, 4, 2, 96, 96, 32, 32, 32, 2>(B.t4, &P.s4pw[0][0], P.s4b, P.alpha, B.n);
  pointwise<V, 4, 2, 32, 32, 16, 16, 16, 2>(B.n, &P.c4w[0][0], P.c4b, P.alpha, B.p);
  denseHead<V4>(B.p, &P.dw[0][0], P.db, out4);
}
} // namespace eeball::cnn::kernels
