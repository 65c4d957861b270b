#pragma once
// SIMD kernels, templated on the vector type and on every layer shape (unrolled at compile
// time, no run-time graph). Included only by translation units compiled for one level
// (Level_sse42.cpp with -march=silvermont, Level_avx2.cpp with -mavx2 -mfma) and by the
// kernel tests compiled the same way. No std:: inline code is used here, so no SIMD-compiled
// copy of a shared inline function can leak into baseline code.
#include <cstdint>
#include <immintrin.h>

#include "Layout.h"

#define EEB_INLINE inline __attribute__((always_inline))
#define EEB_UNROLL _Pragma("GCC unroll 16")

namespace cnn::kernels
{
// ---------------------------------------------------------------- vector types
/// 4-wide SSE (no FMA: Silvermont has none).
struct VSse
{
  using T = __m128;
  static constexpr int W = 4;
  static EEB_INLINE T zero() { return _mm_setzero_ps(); }
  static EEB_INLINE T set1(float v) { return _mm_set1_ps(v); }
  // every 4-float access of the kernels is 16-byte aligned (Layout.h), so legacy-SSE
  // instructions can take them as memory operands
  static EEB_INLINE T load(const float* p) { return _mm_load_ps(p); }
  static EEB_INLINE T bcast(const float* p) { return _mm_set1_ps(*p); }
  static EEB_INLINE T bcast4(const float* p) { return _mm_load_ps(p); }
  /// base[c] in every lane; base 16-byte aligned: one aligned load serves 4 consecutive c
  static EEB_INLINE T bcastC(const float* base, int c)
  {
    const T v = _mm_load_ps(base + (c & ~3));
    switch(c & 3)
    {
      case 0: return _mm_shuffle_ps(v, v, 0x00);
      case 1: return _mm_shuffle_ps(v, v, 0x55);
      case 2: return _mm_shuffle_ps(v, v, 0xAA);
      default: return _mm_shuffle_ps(v, v, 0xFF);
    }
  }
  static EEB_INLINE void store(float* p, T v) { _mm_store_ps(p, v); }
  static EEB_INLINE T fma(T a, T b, T c) { return _mm_add_ps(_mm_mul_ps(a, b), c); }
  static EEB_INLINE T max(T a, T b) { return _mm_max_ps(a, b); }
  static EEB_INLINE T mul(T a, T b) { return _mm_mul_ps(a, b); }
  static EEB_INLINE T add(T a, T b) { return _mm_add_ps(a, b); }
  static EEB_INLINE T leaky(T x, T alpha) { return _mm_max_ps(x, _mm_mul_ps(x, alpha)); } // 0 <= alpha <= 1
  static EEB_INLINE T unpacklo(T a, T b) { return _mm_unpacklo_ps(a, b); }
  static EEB_INLINE T unpackhi(T a, T b) { return _mm_unpackhi_ps(a, b); }
  template <int IMM>
  static EEB_INLINE T shuffle(T a, T b) { return _mm_shuffle_ps(a, b, IMM); }
  /// the horizontal max-pool partner of each lane (planar feature blocks)
  static EEB_INLINE T poolPartner(T v) { return _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)); }
  static EEB_INLINE float hsum(T v)
  {
    v = _mm_add_ps(v, _mm_movehl_ps(v, v));
    v = _mm_add_ss(v, _mm_shuffle_ps(v, v, 1));
    return _mm_cvtss_f32(v);
  }
};

#if defined(__AVX2__) && defined(__FMA__)
/// 4-wide with FMA (AVX2 level, for 4-channel layers).
struct VSseFma : VSse
{
  static EEB_INLINE T fma(T a, T b, T c) { return _mm_fmadd_ps(a, b, c); }
  static EEB_INLINE T bcast(const float* p) { return _mm_broadcast_ss(p); }
  static EEB_INLINE T bcastC(const float* base, int c) { return _mm_broadcast_ss(base + c); }
};

/// 8-wide AVX2 + FMA.
struct VAvx
{
  using T = __m256;
  static constexpr int W = 8;
  static EEB_INLINE T zero() { return _mm256_setzero_ps(); }
  static EEB_INLINE T set1(float v) { return _mm256_set1_ps(v); }
  static EEB_INLINE T load(const float* p) { return _mm256_loadu_ps(p); }
  static EEB_INLINE T bcast(const float* p) { return _mm256_broadcast_ss(p); }
  static EEB_INLINE T bcast4(const float* p) { return _mm256_broadcast_ps(reinterpret_cast<const __m128*>(p)); }
  static EEB_INLINE T bcastC(const float* base, int c) { return _mm256_broadcast_ss(base + c); }
  static EEB_INLINE void store(float* p, T v) { _mm256_storeu_ps(p, v); }
  static EEB_INLINE T fma(T a, T b, T c) { return _mm256_fmadd_ps(a, b, c); }
  static EEB_INLINE T max(T a, T b) { return _mm256_max_ps(a, b); }
  static EEB_INLINE T mul(T a, T b) { return _mm256_mul_ps(a, b); }
  static EEB_INLINE T add(T a, T b) { return _mm256_add_ps(a, b); }
  static EEB_INLINE T leaky(T x, T alpha) { return _mm256_max_ps(x, _mm256_mul_ps(x, alpha)); }
  static EEB_INLINE T unpacklo(T a, T b) { return _mm256_unpacklo_ps(a, b); }
  static EEB_INLINE T unpackhi(T a, T b) { return _mm256_unpackhi_ps(a, b); }
  template <int IMM>
  static EEB_INLINE T shuffle(T a, T b) { return _mm256_shuffle_ps(a, b, IMM); }
  static EEB_INLINE T poolPartner(T v) { return _mm256_permute2f128_ps(v, v, 1); }
  static EEB_INLINE float hsum(T v)
  {
    return VSse::hsum(_mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1)));
  }
};
#endif

constexpr int pixelBlock(int vectorsPerPixel, int pixels)
{
  int pb = 1;
  while(pb * 2 * vectorsPerPixel <= 8 && pixels % (pb * 2) == 0 && pb < 8)
    pb *= 2;
  return pb;
}

// ---------------------------------------------------------------- input conversion
/// uint8 RGB 32x32 HWC -> float, layout detail::Buffers::x (pixel-parity split, RGB0).
template <class V>
EEB_INLINE void convertInputRows(const std::uint8_t* patch, float* x, int r0, int r1)
{
  // 16 bytes at 12k hold cols 4k..4k+3 (+4 spare): E gets cols 4k, 4k+2, O gets 4k+1, 4k+3
  const __m128i mask = _mm_setr_epi8(0, 1, 2, -1, 6, 7, 8, -1, 3, 4, 5, -1, 9, 10, 11, -1);
  alignas(16) std::uint8_t last[112];
  for(int r = r0; r < r1; ++r)
  {
    const std::uint8_t* row = patch + r * 96;
    if(r == 31) // the last group would read 4 bytes past the patch
    {
      for(int i = 0; i < 96; ++i)
        last[i] = row[i];
      row = last;
    }
    float* e = x + r * detail::kXRowStride + detail::kXRowE;
    float* o = x + r * detail::kXRowStride + detail::kXRowO;
    EEB_UNROLL
    for(int k = 0; k < 8; ++k)
    {
      const __m128i v = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 12 * k)), mask);
      if constexpr(V::W == 8)
      {
        _mm256_storeu_ps(e + 8 * k, _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(v)));
        _mm256_storeu_ps(o + 8 * k, _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_srli_si128(v, 8))));
      }
      else
      {
        _mm_storeu_ps(e + 8 * k, _mm_cvtepi32_ps(_mm_cvtepu8_epi32(v)));
        _mm_storeu_ps(e + 8 * k + 4, _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_srli_si128(v, 4))));
        _mm_storeu_ps(o + 8 * k, _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_srli_si128(v, 8))));
        _mm_storeu_ps(o + 8 * k + 4, _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_srli_si128(v, 12))));
      }
    }
  }
}

/// uint8 RGB 32x32 HWC -> float, layout detail::Buffers::x (pixel-parity split, RGB0).
template <class V>
EEB_INLINE void convertInput(const std::uint8_t* patch, float* x)
{
  convertInputRows<V>(patch, x, 0, 32);
}

// ---------------------------------------------------------------- first depthwise (3 -> 3, pixel pairs)
/// Depthwise 3x3 s2 on the converted input. w: [9][8] taps x (RGB0 duplicated). out: [16*16][4].
template <class V>
EEB_INLINE void depthwiseInputRow(const float* x, const float* w, float* out, int y)
{
  constexpr int PPV = V::W / 4;         // output pixels per vector
  constexpr int NV = 16 / PPV;          // vectors per output row
  constexpr int PB = NV > 8 ? 8 : NV;   // vectors in flight
  for(int v0 = 0; v0 < NV; v0 += PB)
  {
    typename V::T acc[PB];
    EEB_UNROLL
    for(int b = 0; b < PB; ++b)
      acc[b] = V::zero();
    EEB_UNROLL
    for(int dy = 0; dy < 3; ++dy)
    {
      const float* row = x + (2 * y + dy) * detail::kXRowStride;
      const typename V::T w0 = V::load(w + (dy * 3 + 0) * 8), w1 = V::load(w + (dy * 3 + 1) * 8),
                          w2 = V::load(w + (dy * 3 + 2) * 8);
      EEB_UNROLL
      for(int b = 0; b < PB; ++b)
      {
        const int j = (v0 + b) * PPV; // first output column of this vector
        acc[b] = V::fma(V::load(row + detail::kXRowE + j * 4), w0, acc[b]);
        acc[b] = V::fma(V::load(row + detail::kXRowO + j * 4), w1, acc[b]);
        acc[b] = V::fma(V::load(row + detail::kXRowE + (j + 1) * 4), w2, acc[b]);
      }
    }
    EEB_UNROLL
    for(int b = 0; b < PB; ++b)
      V::store(out + (y * 16 + (v0 + b) * PPV) * 4, acc[b]);
  }
}

/// Depthwise 3x3 s2 on the converted input. w: [9][8] taps x (RGB0 duplicated). out: [16*16][4].
template <class V>
EEB_INLINE void depthwiseInput(const float* x, const float* w, float* out)
{
  for(int y = 0; y < 16; ++y)
    depthwiseInputRow<V>(x, w, out, y);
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
  constexpr int PB = pixelBlock(NV, NPIX);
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
/// t1 [256][4] (RGB0 per pixel) -> 1x1 conv 3->8 + bias + LeakyReLU, pixel-vectorised, written as
/// planar feature blocks (Layout.h featureOffset). wb: [32][8] pre-broadcast: weight (c, o) at
/// row c*8+o (c < 3), bias o at row 24+o.
template <class V>
EEB_INLINE void pointwiseInputPlanarRow(const float* t1, const float* wb, float alpha, float* f, int y)
{
  constexpr int W = V::W, NB = 16 / W, PPV = W / 4;
  const typename V::T a = V::set1(alpha);
  EEB_UNROLL
  for(int blk = y * NB; blk < (y + 1) * NB; ++blk)
  {
    const float* src = t1 + blk * W * 4;
    const typename V::T t0 = V::load(src), t1v = V::load(src + PPV * 4), t2 = V::load(src + 2 * PPV * 4),
                        t3 = V::load(src + 3 * PPV * 4);
    const typename V::T u0 = V::unpacklo(t0, t1v), u1 = V::unpackhi(t0, t1v), u2 = V::unpacklo(t2, t3),
                        u3 = V::unpackhi(t2, t3);
    const typename V::T r = V::template shuffle<0x44>(u0, u2), g = V::template shuffle<0xEE>(u0, u2),
                        b = V::template shuffle<0x44>(u1, u3);
    float* dst = f + blk * 8 * W;
    EEB_UNROLL
    for(int o = 0; o < 8; ++o)
    {
      typename V::T acc = V::fma(r, V::load(wb + o * 8), V::load(wb + (24 + o) * 8));
      acc = V::fma(g, V::load(wb + (8 + o) * 8), acc);
      acc = V::fma(b, V::load(wb + (16 + o) * 8), acc);
      V::store(dst + o * W, V::leaky(acc, a));
    }
  }
}

/// t1 [256][4] (RGB0 per pixel) -> 1x1 conv 3->8 + bias + LeakyReLU, pixel-vectorised, written as
/// planar feature blocks (Layout.h featureOffset). wb: [32][8] pre-broadcast: weight (c, o) at
/// row c*8+o (c < 3), bias o at row 24+o.
template <class V>
EEB_INLINE void pointwiseInputPlanar(const float* t1, const float* wb, float alpha, float* f)
{
  for(int y = 0; y < 16; ++y)
    pointwiseInputPlanarRow<V>(t1, wb, alpha, f, y);
}

// ---------------------------------------------------------------- exit head (planar features)
/// Exit contributions of the pooled rows [y0, y1) (feature rows 2*y0 .. 2*y1-1), accumulated into acc[4].
template <class V>
EEB_INLINE void exitRows(const float* f, const float* ewp, typename V::T* acc, int y0, int y1)
{
  constexpr int W = V::W, NB = 16 / W;
  if constexpr(W == 8)
  {
    // lanes l and l+4 are horizontal neighbours: pair two channels so no lane is wasted
    for(int y = y0; y < y1; ++y)
      EEB_UNROLL
      for(int xb = 0; xb < NB; ++xb)
        EEB_UNROLL
        for(int c = 0; c < 8; c += 2)
        {
          const float* r0 = f + (((2 * y) * NB + xb) * 8 + c) * W;
          const float* r1 = f + (((2 * y + 1) * NB + xb) * 8 + c) * W;
          const __m256 v0 = _mm256_max_ps(_mm256_loadu_ps(r0), _mm256_loadu_ps(r1));
          const __m256 v1 = _mm256_max_ps(_mm256_loadu_ps(r0 + W), _mm256_loadu_ps(r1 + W));
          const __m256 m = _mm256_max_ps(_mm256_permute2f128_ps(v0, v1, 0x20), _mm256_permute2f128_ps(v0, v1, 0x31));
          // m = [pooled c | pooled c+1] for the pooled columns xb*4 .. xb*4+3
          acc[(c / 2) & 3] = V::fma(m, _mm256_loadu_ps(ewp + ((y * NB + xb) * 4 + c / 2) * 8), acc[(c / 2) & 3]);
        }
  }
  else
  {
    for(int y = y0; y < y1; ++y)
      EEB_UNROLL
      for(int xb = 0; xb < NB; ++xb)
        EEB_UNROLL
        for(int c = 0; c < 8; ++c)
        {
          const typename V::T v = V::max(V::load(f + (((2 * y) * NB + xb) * 8 + c) * W),
                                         V::load(f + (((2 * y + 1) * NB + xb) * 8 + c) * W));
          const typename V::T m = V::max(v, V::poolPartner(v));
          acc[c & 3] = V::fma(m, V::load(ewp + ((y * NB + xb) * 8 + c) * W), acc[c & 3]);
        }
  }
}

/// 2x2 max pool of the planar features and dot with the exit weights: W = 8: ewp [8 y][2 xb][4 c-pair][2][4]
/// (pooled columns xb*4..+3 of channels c, c+1); W = 4: [8 y][4 xb][8 c][4], zero at partner lanes.
template <class V>
EEB_INLINE float exitLogitPlanar(const float* f, const float* ewp, float bias)
{
  typename V::T acc[4] = {V::zero(), V::zero(), V::zero(), V::zero()};
  exitRows<V>(f, ewp, acc, 0, 8);
  return V::hsum(V::add(V::add(acc[0], acc[1]), V::add(acc[2], acc[3]))) + bias;
}

// ---------------------------------------------------------------- conv1 on planar features
/// 1x1 conv 8->4 + bias + LeakyReLU on the planar features, pixel-vectorised; output NHWC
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
      x[c] = V::load(src + c * W);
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
template <class V>
EEB_INLINE float exitLogit(const detail::Packed& P, const detail::Buffers& B)
{
  if constexpr(V::W == 8)
    return exitLogitPlanar<V>(B.f, P.ew8, P.exitBias);
  else
    return exitLogitPlanar<V>(B.f, P.ew4, P.exitBias);
}

template <class V, class V4>
EEB_INLINE void features(const detail::Packed& P, const std::uint8_t* patch, detail::Buffers& B)
{
  // row-interleaved so the shuffle-port-bound conversion overlaps the FMA-bound convolution;
  // converted one output row ahead (no store-forwarding stalls on the split loads)
  convertInputRows<V>(patch, B.x, 0, 3);
  for(int y = 0; y < 16; ++y)
  {
    if(y < 15)
      convertInputRows<V>(patch, B.x, 2 * y + 3, 2 * y + 5 > 32 ? 32 : 2 * y + 5);
    depthwiseInputRow<V>(B.x, &P.l1dw[0][0], B.t1, y);
    if(y > 0)
      pointwiseInputPlanarRow<V>(B.t1, &P.l1pwB[0][0], P.alpha, B.f, y - 1);
  }
  pointwiseInputPlanarRow<V>(B.t1, &P.l1pwB[0][0], P.alpha, B.f, 15);
}

template <class V, class V4>
EEB_INLINE void stage2(const detail::Packed& P, detail::Buffers& B, float* out4)
{
  conv1Planar<V>(B.f, &P.c1wB[0][0], P.alpha, B.g);
  depthwise<V, 16, 4, 4, 2>(B.g, &P.s2dw[0][0], B.t2);
  pointwise<V, 64, 8, 8, 8, 16, 16, 16, 8>(B.t2, &P.s2pw[0][0], P.s2b, P.alpha, B.h);
  pointwise<V, 64, 8, 16, 16, 8, 8, 8, 9>(B.h, &P.c2w[0][0], P.c2b, P.alpha, B.c3);
  depthwise<V, 8, 8, 8, 4>(B.c3, &P.s3dw[0][0], B.t3);
  pointwise<V, 16, 4, 32, 32, 20, 24, 24, 4>(B.t3, &P.s3pw[0][0], P.s3b, P.alpha, B.m);
  pointwise<V, 16, 4, 20, 24, 12, 16, 16, 5>(B.m, &P.c3w[0][0], P.c3b, P.alpha, B.c4);
  depthwise<V, 4, 12, 16, 8>(B.c4, &P.s4dw[0][0], B.t4);
  pointwise<V, 4, 2, 96, 96, 32, 32, 32, 2>(B.t4, &P.s4pw[0][0], P.s4b, P.alpha, B.n);
  pointwise<V, 4, 2, 32, 32, 16, 16, 16, 2>(B.n, &P.c4w[0][0], P.c4b, P.alpha, B.p);
  denseHead<V4>(B.p, &P.dw[0][0], P.db, out4);
}
} // namespace cnn::kernels
