#pragma once
// The x86 pieces of the CNN kernels (included by Kernels.h only, so only by the translation units of
// the x86 levels and their kernel tests): the vector types of the sse42 level (VSse) and of the avx2
// level (VAvx, VSseFma), the input conversion by byte shuffles and the AVX2 level's half-tail 1x1
// convolution. Every vector type provides the same operations (VectorsNeon.h has the NEON one).
#include <cstdint>
#include <immintrin.h>

#include "Layout.h"

namespace eeball::cnn::kernels
{
// ---------------------------------------------------------------- input conversion (planar): the x86 byte shuffles
/// pshufb masks of the 4-wide input conversion: [channel][16-byte load][output byte]. A half row (16
/// pixels, 48 bytes, three loads) -> one channel's even pixels in bytes 0-7 and its odd pixels in 8-15.
struct InputMasks
{
  alignas(16) std::int8_t m[3][3][16];
};
constexpr InputMasks makeInputMasks()
{
  InputMasks k{};
  for(int c = 0; c < 3; ++c)
    for(int l = 0; l < 3; ++l)
      for(int i = 0; i < 16; ++i)
      {
        const int p = i < 8 ? 2 * i : 2 * (i - 8) + 1, b = 3 * p + c; // pixel of the half row, its byte
        k.m[c][l][i] = b / 16 == l ? static_cast<std::int8_t>(b % 16) : static_cast<std::int8_t>(-1);
      }
  return k;
}
constexpr InputMasks kInputMasks = makeInputMasks(); // internal linkage: no symbol shared between levels

/// uint8 RGB 32x32 HWC, half h (16 pixels) of row r -> float, layout detail::Buffers::x (planes split by
/// column parity), 4-wide.
EEB_INLINE void convertHalfRow4(const std::uint8_t* patch, float* x, int r, int h)
{
  float* dst = x + r * detail::kXRowStride + 8 * h;
  const std::uint8_t* src = patch + r * 96 + h * 48;
  const __m128i l0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src)),
                l1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 16)),
                l2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 32));
  EEB_UNROLL
  for(int c = 0; c < 3; ++c)
  {
    const __m128i* m = reinterpret_cast<const __m128i*>(kInputMasks.m[c]);
    const __m128i v = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(l0, _mm_load_si128(m)),
                                                _mm_shuffle_epi8(l1, _mm_load_si128(m + 1))),
                                   _mm_shuffle_epi8(l2, _mm_load_si128(m + 2)));
    float* e = dst + c * detail::kXPlane + detail::kXPlaneE;
    float* o = dst + c * detail::kXPlane + detail::kXPlaneO;
    _mm_store_ps(e, _mm_cvtepi32_ps(_mm_cvtepu8_epi32(v)));
    _mm_store_ps(e + 4, _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_srli_si128(v, 4))));
    _mm_store_ps(o, _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_srli_si128(v, 8))));
    _mm_store_ps(o + 4, _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_srli_si128(v, 12))));
  }
}

#if defined(__AVX2__)
/// 8-wide: a whole row at once, the two half rows in the two 128-bit lanes: the 4-wide byte shuffles
/// (3 per channel), then vpmovzxbd from a stack copy (a load, not a shuffle) -> 12 float vectors.
EEB_INLINE void convertRow8(const std::uint8_t* patch, float* x, int r)
{
  const std::uint8_t* row = patch + r * 96;
  __m256i l[3];
  EEB_UNROLL
  for(int k = 0; k < 3; ++k)
    l[k] = _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(row + 48 + 16 * k),
                               reinterpret_cast<const __m128i*>(row + 16 * k));
  alignas(32) std::uint8_t bytes[3][32]; // [channel][half][8 even, 8 odd]
  EEB_UNROLL
  for(int c = 0; c < 3; ++c)
  {
    const __m128i* m = reinterpret_cast<const __m128i*>(kInputMasks.m[c]);
    const __m256i v = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(l[0], _mm256_broadcastsi128_si256(_mm_load_si128(m))),
                                                      _mm256_shuffle_epi8(l[1], _mm256_broadcastsi128_si256(_mm_load_si128(m + 1)))),
                                      _mm256_shuffle_epi8(l[2], _mm256_broadcastsi128_si256(_mm_load_si128(m + 2))));
    _mm256_store_si256(reinterpret_cast<__m256i*>(bytes[c]), v);
  }
  EEB_UNROLL
  for(int c = 0; c < 3; ++c)
    EEB_UNROLL
    for(int h = 0; h < 2; ++h)
      EEB_UNROLL
      for(int par = 0; par < 2; ++par)
      {
        const __m256i v = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(bytes[c] + 16 * h + 8 * par)));
        _mm256_store_ps(x + r * detail::kXRowStride + c * detail::kXPlane + (par ? detail::kXPlaneO : detail::kXPlaneE) + 8 * h,
                        _mm256_cvtepi32_ps(v));
      }
}
#endif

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
  static EEB_INLINE T loadu(const float* p) { return _mm_loadu_ps(p); }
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
  static EEB_INLINE float hsum(T v)
  {
    v = _mm_add_ps(v, _mm_movehl_ps(v, v));
    v = _mm_add_ss(v, _mm_shuffle_ps(v, v, 1));
    return _mm_cvtss_f32(v);
  }
  // ---- the level-specific steps of the generic kernels (Kernels.h)
  /// accumulators pointwise() keeps in flight (mul + add needs a temporary per chain)
  static constexpr int kPointwiseAcc = 8;
  /// part 0 or 1 of row r of the input conversion: half row `part`
  static EEB_INLINE void convertRowPart(const std::uint8_t* patch, float* x, int r, int part)
  {
    convertHalfRow4(patch, x, r, part);
  }
  /// natural column order -> the feature lane order (Layout.h laneToX): the same for 4 lanes
  static EEB_INLINE T toFeatureLanes(T v) { return v; }
  /// the exit's 2x2 max pool across columns: lanes 2k and 2k+1 are horizontal neighbours
  static EEB_INLINE T poolPairs(T v0, T v1) { return max(shuffle<0x88>(v0, v1), shuffle<0xDD>(v0, v1)); }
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
  static EEB_INLINE T loadu(const float* p) { return _mm256_loadu_ps(p); }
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
  static EEB_INLINE float hsum(T v)
  {
    return VSse::hsum(_mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1)));
  }
  // ---- the level-specific steps of the generic kernels (Kernels.h)
  /// with FMA 12 accumulators leave registers for the weights and the broadcast
  static constexpr int kPointwiseAcc = 12;
  /// the whole row in part 0
  static EEB_INLINE void convertRowPart(const std::uint8_t* patch, float* x, int r, int part)
  {
    if(part == 0)
      convertRow8(patch, x, r);
  }
  /// natural column order -> the feature lane order 0 2 4 6 1 3 5 7 (Layout.h laneToX)
  static EEB_INLINE T toFeatureLanes(T v) { return _mm256_permutevar8x32_ps(v, _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7)); }
  /// the exit's 2x2 max pool across columns: lanes l and l+4 are horizontal neighbours (Layout.h laneToX)
  static EEB_INLINE T poolPairs(T v0, T v1)
  {
    return max(_mm256_permute2f128_ps(v0, v1, 0x20), _mm256_permute2f128_ps(v0, v1, 0x31));
  }
};
#endif

#if defined(__AVX2__) && defined(__FMA__)
/// 1x1 convolution + bias + LeakyReLU with COUT = 8 * NVF + 4 on the AVX2 level, without the 4 padding
/// lanes pointwise() would compute: the NVF full vectors as there, the last 4 outputs from one vector per
/// PAIR of input channels (vbroadcastsd puts x[c], x[c+1] in every lane pair; wt [CIN/2][8] holds
/// w(c, o), w(c+1, o) for o = 0..3, bt [8] the bias in the even lanes), the lane pairs summed for two
/// pixels by one hadd. w, bias, in/out layouts: as pointwise().
template <int NPIX, int PW, int CIN, int IN_STRIDE, int NVF, int WS, int OUT_STRIDE, int OUT_ROWPIX>
EEB_INLINE void pointwiseHalfTail(const float* in, const float* w, const float* bias, const float* wt, const float* bt,
                                  float alpha, float* out)
{
  using V = VAvx;
  constexpr int PB1 = pixelBlock(NVF + 1, NPIX, 12), PB = PB1 < 2 ? 2 : PB1; // pixels come in hadd pairs
  static_assert(CIN % 2 == 0 && NPIX % PB == 0 && PW % 2 == 0, "pointwiseHalfTail: pixel and channel pairs");
  static_assert(8 * NVF + 4 <= WS && 8 * NVF + 4 <= OUT_STRIDE && IN_STRIDE % 4 == 0 && OUT_STRIDE % 4 == 0,
                "pointwiseHalfTail: padded widths");
  const V::T a = V::set1(alpha);
  for(int p0 = 0; p0 < NPIX; p0 += PB)
  {
    V::T acc[PB][NVF], tail[PB];
    EEB_UNROLL
    for(int b = 0; b < PB; ++b)
    {
      tail[b] = V::load(bt);
      EEB_UNROLL
      for(int k = 0; k < NVF; ++k)
        acc[b][k] = V::load(bias + k * 8);
    }
    EEB_UNROLL
    for(int c = 0; c < CIN; c += 2)
    {
      EEB_UNROLL
      for(int h = 0; h < 2; ++h)
      {
        V::T wk[NVF];
        EEB_UNROLL
        for(int k = 0; k < NVF; ++k)
          wk[k] = V::load(w + (c + h) * WS + k * 8);
        EEB_UNROLL
        for(int b = 0; b < PB; ++b)
        {
          const V::T x = V::bcast(in + (p0 + b) * IN_STRIDE + c + h);
          EEB_UNROLL
          for(int k = 0; k < NVF; ++k)
            acc[b][k] = V::fma(x, wk[k], acc[b][k]);
        }
      }
      const V::T wp = V::load(wt + (c / 2) * 8);
      EEB_UNROLL
      for(int b = 0; b < PB; ++b)
        tail[b] = V::fma(_mm256_castpd_ps(_mm256_broadcast_sd(reinterpret_cast<const double*>(in + (p0 + b) * IN_STRIDE + c))),
                         wp, tail[b]);
    }
    EEB_UNROLL
    for(int b = 0; b < PB; b += 2)
    {
      // [p o0, p o1, q o0, q o1 | p o2, p o3, q o2, q o3] -> [p o0..o3 | q o0..o3]
      const V::T pairs = _mm256_hadd_ps(tail[b], tail[b + 1]);
      const V::T t = V::leaky(_mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(pairs), 0xD8)), a);
      EEB_UNROLL
      for(int q = 0; q < 2; ++q)
      {
        const int p = p0 + b + q;
        float* o = out + ((p / PW) * OUT_ROWPIX + p % PW) * OUT_STRIDE;
        EEB_UNROLL
        for(int k = 0; k < NVF; ++k)
          V::store(o + k * 8, V::leaky(acc[b + q][k], a));
        _mm_store_ps(o + 8 * NVF, q == 0 ? _mm256_castps256_ps128(t) : _mm256_extractf128_ps(t, 1));
      }
    }
  }
}
#endif

} // namespace eeball::cnn::kernels
