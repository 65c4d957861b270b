#include "eeball/perception/PatchKernels.h"
#include "eeball/perception/PatchKernelTables.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace eeball::patch_kernels
{
namespace
{
constexpr int kSide = BallPatch::side;

// The horizontal pass: the SIMD kernels gather with byte shuffles (both halves of the row, 0 from
// the other half) and multiply the pairs with pmaddwd, which gives the same int32 sums.

void horizontalScalar(const int16_t* line, const PatchExtractor::LinearTable& t, int16_t* hor)
{
  for(int dx = 0; dx < kSide; ++dx)
    hor[dx] = static_cast<int16_t>((line[t.ofs0[dx]] * t.a0[dx] + line[t.ofs1[dx]] * t.a1[dx]) >> 4);
}

using tables::kShift, tables::kHalf, tables::kCrToR, tables::kCrToG, tables::kCbToG, tables::kCbToB;
using tables::sampleContiguousFrom, tables::sampleContiguousNv12From;
/// The SIMD rows' pmaddwd word pairs: (v, 1) . (coefficient, kHalf) adds the rounding in the same
/// multiply-add; (vb, vr) . (kCbToG, kCrToG) is green's sum.
constexpr int pairWord(int low, int high)
{
  return static_cast<int>((static_cast<uint32_t>(high & 0xffff) << 16) | static_cast<uint32_t>(low & 0xffff));
}
constexpr int kPairR = pairWord(kCrToR, kHalf), kPairB = pairWord(kCbToB, kHalf), kPairG = pairWord(kCbToG, kCrToG);

/// 32 pixels of planar Y, Cr, Cb to interleaved RGB: OpenCV's YCrCb2RGB_i<uchar>, i.e.
/// cv::cvtColor(COLOR_YCrCb2RGB). Planar int arithmetic that the compiler vectorises, then one
/// interleaving pass.
void convertRowScalar(const int16_t* y, const int16_t* cr, const int16_t* cb, uint8_t* out)
{
  uint8_t r[kSide], g[kSide], b[kSide];
  for(int i = 0; i < kSide; ++i)
  {
    const int vr = cr[i] - 128, vb = cb[i] - 128;
    r[i] = static_cast<uint8_t>(std::clamp(y[i] + ((vr * kCrToR + kHalf) >> kShift), 0, 255));
    g[i] = static_cast<uint8_t>(std::clamp(y[i] + ((vb * kCbToG + vr * kCrToG + kHalf) >> kShift), 0, 255));
    b[i] = static_cast<uint8_t>(std::clamp(y[i] + ((vb * kCbToB + kHalf) >> kShift), 0, 255));
  }
  for(int i = 0; i < kSide; ++i, out += 3)
    out[0] = r[i], out[1] = g[i], out[2] = b[i];
}

void sampleContiguousScalar(const uint8_t* row, int, int x0, int n, int16_t* y, int16_t* cr, int16_t* cb)
{
  sampleContiguousFrom(row, x0, 0, n, y, cr, cb);
}

void sampleContiguousNv12Scalar(const uint8_t* yRow, const uint8_t* uvRow, int, int x0, int n, int16_t* y, int16_t* cr,
                                int16_t* cb)
{
  sampleContiguousNv12From(yRow, uvRow, x0, 0, n, y, cr, cb);
}

#if defined(__x86_64__) || defined(__i386__)
/// 16 int16 samples (0..255) as bytes
__attribute__((target("ssse3"))) inline __m128i bytes16(const int16_t* v)
{
  return _mm_packus_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(v)),
                          _mm_loadu_si128(reinterpret_cast<const __m128i*>(v + 8)));
}

__attribute__((target("ssse3"))) void horizontalSsse3(const int16_t* line, const PatchExtractor::LinearTable& t,
                                                      int16_t* hor)
{
  const __m128i first = bytes16(line), second = bytes16(line + 16);
  const __m128i zero = _mm_setzero_si128();
  for(int h = 0; h < kSide; h += 16)
  {
    // (no lambdas here: they would not get the function's target)
    const __m128i g0 = _mm_or_si128(_mm_shuffle_epi8(first, _mm_load_si128(reinterpret_cast<const __m128i*>(t.lo0.data() + h))),
                                    _mm_shuffle_epi8(second, _mm_load_si128(reinterpret_cast<const __m128i*>(t.hi0.data() + h))));
    const __m128i g1 = _mm_or_si128(_mm_shuffle_epi8(first, _mm_load_si128(reinterpret_cast<const __m128i*>(t.lo1.data() + h))),
                                    _mm_shuffle_epi8(second, _mm_load_si128(reinterpret_cast<const __m128i*>(t.hi1.data() + h))));
    for(int q = 0; q < 2; ++q)  // 8 outputs: h + 8q ..
    {
      const __m128i s0 = q ? _mm_unpackhi_epi8(g0, zero) : _mm_unpacklo_epi8(g0, zero);
      const __m128i s1 = q ? _mm_unpackhi_epi8(g1, zero) : _mm_unpacklo_epi8(g1, zero);
      const __m128i w0 = _mm_load_si128(reinterpret_cast<const __m128i*>(t.a0.data() + h + 8 * q));
      const __m128i w1 = _mm_load_si128(reinterpret_cast<const __m128i*>(t.a1.data() + h + 8 * q));
      const __m128i lo = _mm_srai_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(s0, s1), _mm_unpacklo_epi16(w0, w1)), 4);
      const __m128i hi = _mm_srai_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(s0, s1), _mm_unpackhi_epi16(w0, w1)), 4);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(hor + h + 8 * q), _mm_packs_epi32(lo, hi));
    }
  }
}
/// convertRowScalar in 8-pixel int16 vectors: each product sum in int32 by pmaddwd (with the
/// rounding constant as a second pair), >> 14, plus Y, saturated to bytes (= the clamp), then
/// interleaved to RGB by byte shuffles.
/// The convert rows' interleave: 16 pixels' r, g, b bytes -> 48 bytes, output byte p taking channel
/// p % 3 of pixel p / 3: [output block][channel][byte] pshufb masks.
constexpr auto kInterleaveMasks = [] {
  std::array<std::array<std::array<uint8_t, 16>, 3>, 3> m{};
  for(int b = 0; b < 3; ++b)
    for(int c = 0; c < 3; ++c)
      for(int k = 0; k < 16; ++k)
      {
        const int p = 16 * b + k;
        m[b][c][k] = p % 3 == c ? static_cast<uint8_t>(p / 3) : 0x80;
      }
  return m;
}();

__attribute__((target("ssse3"))) void convertRowSsse3(const int16_t* y, const int16_t* cr, const int16_t* cb,
                                                     uint8_t* out)
{
  const __m128i c128 = _mm_set1_epi16(128), one = _mm_set1_epi16(1);
  const __m128i wr = _mm_set1_epi32(kPairR), wb = _mm_set1_epi32(kPairB), wg = _mm_set1_epi32(kPairG);
  const __m128i half = _mm_set1_epi32(kHalf);
  __m128i planes[3][2];  // r, g, b bytes, pixels 0-15 and 16-31
  for(int k = 0; k < kSide; k += 16)
  {
    __m128i r16[2], g16[2], b16[2];
    for(int q = 0; q < 2; ++q)
    {
      const int i = k + 8 * q;
      const __m128i Y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(y + i));
      const __m128i vr = _mm_sub_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cr + i)), c128);
      const __m128i vb = _mm_sub_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(cb + i)), c128);
      const __m128i dr = _mm_packs_epi32(_mm_srai_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(vr, one), wr), kShift),
                                         _mm_srai_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(vr, one), wr), kShift));
      const __m128i db = _mm_packs_epi32(_mm_srai_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(vb, one), wb), kShift),
                                         _mm_srai_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(vb, one), wb), kShift));
      const __m128i dg = _mm_packs_epi32(
          _mm_srai_epi32(_mm_add_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(vb, vr), wg), half), kShift),
          _mm_srai_epi32(_mm_add_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(vb, vr), wg), half), kShift));
      r16[q] = _mm_add_epi16(Y, dr);
      g16[q] = _mm_add_epi16(Y, dg);
      b16[q] = _mm_add_epi16(Y, db);
    }
    planes[0][k / 16] = _mm_packus_epi16(r16[0], r16[1]);
    planes[1][k / 16] = _mm_packus_epi16(g16[0], g16[1]);
    planes[2][k / 16] = _mm_packus_epi16(b16[0], b16[1]);
  }
  const auto& masks = kInterleaveMasks;
  for(int half16 = 0; half16 < 2; ++half16)
    for(int b = 0; b < 3; ++b)
    {
      __m128i v = _mm_setzero_si128();
      for(int c = 0; c < 3; ++c)
        v = _mm_or_si128(v, _mm_shuffle_epi8(planes[c][half16],
                                             _mm_loadu_si128(reinterpret_cast<const __m128i*>(masks[b][c].data()))));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 48 * half16 + 16 * b), v);
    }
}

/// 8 pixels at a time from the 32 bytes at their first pair, by byte shuffles that also widen to
/// int16 (0x80 gives the zero high bytes); the pixels near the row's end, where those 32 bytes
/// would run past it, as the scalar kernel.
__attribute__((target("ssse3"))) void sampleContiguousSsse3(const uint8_t* row, int rowBytes, int x0, int n,
                                                            int16_t* y, int16_t* cr, int16_t* cb)
{
  // masks[parity][plane Y, V, U][from the first / second 16 bytes]
  static constexpr auto masks = [] {
    std::array<std::array<std::array<std::array<uint8_t, 16>, 2>, 3>, 2> m{};
    for(int par = 0; par < 2; ++par)
      for(int k = 0; k < 8; ++k)
      {
        const int q = par + k;  // the pixel's index from the first pair's first pixel
        const int ofs[3] = {2 * q, 4 * (q >> 1) + 3, 4 * (q >> 1) + 1};
        for(int c = 0; c < 3; ++c)
        {
          m[par][c][0][2 * k] = ofs[c] < 16 ? static_cast<uint8_t>(ofs[c]) : 0x80;
          m[par][c][1][2 * k] = ofs[c] >= 16 ? static_cast<uint8_t>(ofs[c] - 16) : 0x80;
          m[par][c][0][2 * k + 1] = m[par][c][1][2 * k + 1] = 0x80;
        }
      }
    return m;
  }();
  int i = 0;
  for(; i + 8 <= n; i += 8)
  {
    const int x = x0 + i, first = 4 * (x >> 1);
    if(first + 32 > rowBytes)
      break;
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + first));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + first + 16));
    const auto& mk = masks[x & 1];
    int16_t* out[3] = {y + i, cr + i, cb + i};
    for(int c = 0; c < 3; ++c)
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out[c]),
                       _mm_or_si128(_mm_shuffle_epi8(a, _mm_loadu_si128(reinterpret_cast<const __m128i*>(mk[c][0].data()))),
                                    _mm_shuffle_epi8(b, _mm_loadu_si128(reinterpret_cast<const __m128i*>(mk[c][1].data())))));
  }
  sampleContiguousFrom(row, x0, i, n, y, cr, cb);
}

using tables::kNv12ChromaMasks;

/// NV12 from sample i on: 16 pixels a step (16 Y bytes widened by unpacking with zero; the chroma
/// of pixels 0-7 and 8-15 from the 16 UV bytes at their first pairs, by the shuffles above), then
/// 8, then the rest as the scalar kernel; a step whose loads would pass a row's width bytes stops.
__attribute__((target("ssse3"))) void sampleContiguousNv12Ssse3From(const uint8_t* yRow, const uint8_t* uvRow,
                                                                    int width, int x0, int i, int n, int16_t* y,
                                                                    int16_t* cr, int16_t* cb)
{
  const __m128i zero = _mm_setzero_si128();
  for(; i + 16 <= n; i += 16)
  {
    const int x = x0 + i, first = x & ~1;
    if(x + 16 > width || first + 24 > width)
      break;
    const __m128i Y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(yRow + x));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(y + i), _mm_unpacklo_epi8(Y, zero));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(y + i + 8), _mm_unpackhi_epi8(Y, zero));
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(uvRow + first));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(uvRow + first + 8));
    const __m128i mv = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kNv12ChromaMasks[x & 1][0].data()));
    const __m128i mu = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kNv12ChromaMasks[x & 1][1].data()));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cr + i), _mm_shuffle_epi8(a, mv));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cr + i + 8), _mm_shuffle_epi8(b, mv));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cb + i), _mm_shuffle_epi8(a, mu));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cb + i + 8), _mm_shuffle_epi8(b, mu));
  }
  for(; i + 8 <= n; i += 8)
  {
    const int x = x0 + i, first = x & ~1;
    if(x + 8 > width || first + 16 > width)
      break;
    _mm_storeu_si128(reinterpret_cast<__m128i*>(y + i),
                     _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(yRow + x)), zero));
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(uvRow + first));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cr + i),
                     _mm_shuffle_epi8(a, _mm_loadu_si128(reinterpret_cast<const __m128i*>(kNv12ChromaMasks[x & 1][0].data()))));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cb + i),
                     _mm_shuffle_epi8(a, _mm_loadu_si128(reinterpret_cast<const __m128i*>(kNv12ChromaMasks[x & 1][1].data()))));
  }
  sampleContiguousNv12From(yRow, uvRow, x0, i, n, y, cr, cb);
}

__attribute__((target("ssse3"))) void sampleContiguousNv12Ssse3(const uint8_t* yRow, const uint8_t* uvRow, int width,
                                                                int x0, int n, int16_t* y, int16_t* cr, int16_t* cb)
{
  sampleContiguousNv12Ssse3From(yRow, uvRow, width, x0, 0, n, y, cr, cb);
}

/// NV12 groups: one 16-byte load of the Y row and one of the UV row, a shuffle per plane.
__attribute__((target("ssse3"))) void sampleGroupsNv12Ssse3(const uint8_t* yRow, const uint8_t* uvRow,
                                                            const SampleGroupNv12* groups, int count, int16_t* y,
                                                            int16_t* cr, int16_t* cb)
{
  for(int g = 0; g < count; ++g)
  {
    const SampleGroupNv12& q = groups[g];
    if(!q.ok)
      continue;  // the caller's scalar loop
    const __m128i Y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(yRow + q.yFirst));
    const __m128i UV = _mm_loadu_si128(reinterpret_cast<const __m128i*>(uvRow + q.uvFirst));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(y + 8 * g),
                     _mm_shuffle_epi8(Y, _mm_loadu_si128(reinterpret_cast<const __m128i*>(q.mask[0].data()))));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cr + 8 * g),
                     _mm_shuffle_epi8(UV, _mm_loadu_si128(reinterpret_cast<const __m128i*>(q.mask[1].data()))));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cb + 8 * g),
                     _mm_shuffle_epi8(UV, _mm_loadu_si128(reinterpret_cast<const __m128i*>(q.mask[2].data()))));
  }
}

__attribute__((target("ssse3"))) void sampleGroupsSsse3(const uint8_t* row, const SampleGroup* groups, int count,
                                                        int16_t* y, int16_t* cr, int16_t* cb)
{
  for(int g = 0; g < count; ++g)
  {
    const SampleGroup& q = groups[g];
    if(!q.ok)
      continue;  // the caller's scalar loop
    const __m128i v[3] = {_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + q.first)),
                          _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + q.first + 16)),
                          _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + q.first + 32))};
    int16_t* out[3] = {y + 8 * g, cr + 8 * g, cb + 8 * g};
    for(int c = 0; c < 3; ++c)
    {
      __m128i r = _mm_setzero_si128();
      for(int b = 0; b < 3; ++b)
        r = _mm_or_si128(r, _mm_shuffle_epi8(v[b], _mm_loadu_si128(reinterpret_cast<const __m128i*>(q.mask[c][b].data()))));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out[c]), r);
    }
  }
}
#endif

#if defined(EEBALL_PATCH_AVX2_CLONE) && defined(__x86_64__)
__attribute__((target("avx2"))) void horizontalAvx2(const int16_t* line, const PatchExtractor::LinearTable& t,
                                                    int16_t* hor)
{
  // both halves of the row in both lanes: the in-lane byte shuffle then reaches every sample
  const __m256i first = _mm256_broadcastsi128_si256(bytes16(line));
  const __m256i second = _mm256_broadcastsi128_si256(bytes16(line + 16));
  const __m256i g0 = _mm256_or_si256(_mm256_shuffle_epi8(first, _mm256_load_si256(reinterpret_cast<const __m256i*>(t.lo0.data()))),
                                     _mm256_shuffle_epi8(second, _mm256_load_si256(reinterpret_cast<const __m256i*>(t.hi0.data()))));
  const __m256i g1 = _mm256_or_si256(_mm256_shuffle_epi8(first, _mm256_load_si256(reinterpret_cast<const __m256i*>(t.lo1.data()))),
                                     _mm256_shuffle_epi8(second, _mm256_load_si256(reinterpret_cast<const __m256i*>(t.hi1.data()))));
  for(int h = 0; h < kSide; h += 16)
  {
    // 16 outputs; unpack and pack work per 128-bit lane, so lo holds outputs 0-3 | 8-11, hi 4-7 | 12-15,
    // and packs puts them back in order
    const __m256i s0 = _mm256_cvtepu8_epi16(h ? _mm256_extracti128_si256(g0, 1) : _mm256_castsi256_si128(g0));
    const __m256i s1 = _mm256_cvtepu8_epi16(h ? _mm256_extracti128_si256(g1, 1) : _mm256_castsi256_si128(g1));
    const __m256i w0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(t.a0.data() + h));
    const __m256i w1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(t.a1.data() + h));
    const __m256i lo = _mm256_srai_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(s0, s1), _mm256_unpacklo_epi16(w0, w1)), 4);
    const __m256i hi = _mm256_srai_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(s0, s1), _mm256_unpackhi_epi16(w0, w1)), 4);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(hor + h), _mm256_packs_epi32(lo, hi));
  }
}
/// NV12, 16 pixels a step: the Y bytes widened by vpmovzxbw; the UV bytes of pixels 0-7 and 8-15
/// in the two lanes (16 each, from their first pairs), one in-lane shuffle per chroma plane; the
/// rest by the SSSE3 kernel.
__attribute__((target("avx2"))) void sampleContiguousNv12Avx2(const uint8_t* yRow, const uint8_t* uvRow, int width,
                                                              int x0, int n, int16_t* y, int16_t* cr, int16_t* cb)
{
  int i = 0;
  for(; i + 16 <= n; i += 16)
  {
    const int x = x0 + i, first = x & ~1;
    if(x + 16 > width || first + 24 > width)
      break;
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(y + i),
                        _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(yRow + x))));
    const __m256i uv = _mm256_inserti128_si256(
        _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(uvRow + first))),
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(uvRow + first + 8)), 1);
    const __m256i mv = _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(kNv12ChromaMasks[x & 1][0].data())));
    const __m256i mu = _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(kNv12ChromaMasks[x & 1][1].data())));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(cr + i), _mm256_shuffle_epi8(uv, mv));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(cb + i), _mm256_shuffle_epi8(uv, mu));
  }
  sampleContiguousNv12Ssse3From(yRow, uvRow, width, x0, i, n, y, cr, cb);
}

/// convertRowSsse3 with 16 pixels per vector: the same products and rounding; the two 16-pixel
/// halves of the row in the two 128-bit lanes for the interleave (pshufb works within a lane).
__attribute__((target("avx2"))) void convertRowAvx2(const int16_t* y, const int16_t* cr, const int16_t* cb,
                                                   uint8_t* out)
{
  const __m256i c128 = _mm256_set1_epi16(128), one = _mm256_set1_epi16(1);
  const __m256i wr = _mm256_set1_epi32(kPairR), wb = _mm256_set1_epi32(kPairB), wg = _mm256_set1_epi32(kPairG);
  const __m256i half = _mm256_set1_epi32(kHalf);
  __m256i r16[2], g16[2], b16[2];
  for(int q = 0; q < 2; ++q)  // pixels 16 q .. 16 q + 15
  {
    const int i = 16 * q;
    const __m256i Y = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(y + i));
    const __m256i vr = _mm256_sub_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(cr + i)), c128);
    const __m256i vb = _mm256_sub_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(cb + i)), c128);
    // unpack and pack work within lanes, so the pack restores the pixel order the unpacks split
    const __m256i dr = _mm256_packs_epi32(_mm256_srai_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(vr, one), wr), kShift),
                                          _mm256_srai_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(vr, one), wr), kShift));
    const __m256i db = _mm256_packs_epi32(_mm256_srai_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(vb, one), wb), kShift),
                                          _mm256_srai_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(vb, one), wb), kShift));
    const __m256i dg = _mm256_packs_epi32(
        _mm256_srai_epi32(_mm256_add_epi32(_mm256_madd_epi16(_mm256_unpacklo_epi16(vb, vr), wg), half), kShift),
        _mm256_srai_epi32(_mm256_add_epi32(_mm256_madd_epi16(_mm256_unpackhi_epi16(vb, vr), wg), half), kShift));
    r16[q] = _mm256_add_epi16(Y, dr);
    g16[q] = _mm256_add_epi16(Y, dg);
    b16[q] = _mm256_add_epi16(Y, db);
  }
  // packus interleaves the lanes of its two inputs: 0xD8 puts pixels 0-15 in the low lane, 16-31 in the high
  const __m256i planes[3] = {_mm256_permute4x64_epi64(_mm256_packus_epi16(r16[0], r16[1]), 0xD8),
                             _mm256_permute4x64_epi64(_mm256_packus_epi16(g16[0], g16[1]), 0xD8),
                             _mm256_permute4x64_epi64(_mm256_packus_epi16(b16[0], b16[1]), 0xD8)};
  for(int b = 0; b < 3; ++b)
  {
    __m256i v = _mm256_setzero_si256();
    for(int c = 0; c < 3; ++c)
      v = _mm256_or_si256(v, _mm256_shuffle_epi8(planes[c], _mm256_broadcastsi128_si256(_mm_loadu_si128(
                                                                reinterpret_cast<const __m128i*>(kInterleaveMasks[b][c].data())))));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 16 * b), _mm256_castsi256_si128(v));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 48 + 16 * b), _mm256_extracti128_si256(v, 1));
  }
}
#endif

}  // namespace

int planGroups(const int* yOfs, const int* pairOfs, int n, int rowBytes, SampleGroup* groups)
{
  if(n % 8 != 0)
    return 0;
  for(int g = 0; g < n / 8; ++g)
  {
    SampleGroup& q = groups[g];
    q.first = pairOfs[8 * g];
    q.ok = q.first >= 0 && pairOfs[8 * g + 7] >= 0 && q.first + 48 <= rowBytes;
    for(int k = 0; k < 8 && q.ok; ++k)
    {
      const int i = 8 * g + k;
      const int ofs[3] = {yOfs[i] - q.first, pairOfs[i] + 3 - q.first, pairOfs[i] + 1 - q.first};  // Y, V, U
      for(int c = 0; c < 3; ++c)
      {
        q.ok = q.ok && ofs[c] >= 0 && ofs[c] < 48;
        for(int b = 0; b < 3; ++b)
        {
          q.mask[c][b][2 * k] = ofs[c] / 16 == b ? static_cast<uint8_t>(ofs[c] % 16) : 0x80;
          q.mask[c][b][2 * k + 1] = 0x80;  // the high byte: 0
        }
      }
    }
  }
  return n / 8;
}

int planGroupsNv12(const int* yOfs, const int* pairOfs, int n, int width, SampleGroupNv12* groups)
{
  if(n % 8 != 0)
    return 0;
  for(int g = 0; g < n / 8; ++g)
  {
    SampleGroupNv12& q = groups[g];
    q.yFirst = yOfs[8 * g];
    q.uvFirst = pairOfs[8 * g];
    q.ok = q.yFirst >= 0 && yOfs[8 * g + 7] >= 0 && q.yFirst + 16 <= width && q.uvFirst + 16 <= width;
    for(int k = 0; k < 8 && q.ok; ++k)
    {
      const int i = 8 * g + k;
      const int ofs[3] = {yOfs[i] - q.yFirst, pairOfs[i] + 1 - q.uvFirst, pairOfs[i] - q.uvFirst};  // Y, V, U
      for(int c = 0; c < 3; ++c)
      {
        q.ok = q.ok && ofs[c] >= 0 && ofs[c] < 16;
        q.mask[c][2 * k] = static_cast<uint8_t>(ofs[c] & 15);
        q.mask[c][2 * k + 1] = 0x80;  // the high byte: 0
      }
    }
  }
  return n / 8;
}

const std::vector<KernelSet>& available()
{
  static const std::vector<KernelSet> list = [] {
    std::vector<KernelSet> k{{"scalar", sampleContiguousScalar, nullptr, horizontalScalar, convertRowScalar,
                              sampleContiguousNv12Scalar, nullptr}};
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    if(__builtin_cpu_supports("ssse3"))
      k.push_back({"ssse3", sampleContiguousSsse3, sampleGroupsSsse3, horizontalSsse3, convertRowSsse3,
                   sampleContiguousNv12Ssse3, sampleGroupsNv12Ssse3});
#endif
#if defined(EEBALL_PATCH_AVX2_CLONE) && defined(__x86_64__)
    if(__builtin_cpu_supports("avx2"))
      k.push_back({"avx2", sampleContiguousSsse3, sampleGroupsSsse3, horizontalAvx2, convertRowAvx2,
                   sampleContiguousNv12Avx2, sampleGroupsNv12Ssse3});
#endif
#if defined(__aarch64__)
    k.push_back(neonKernelSet());  // Advanced SIMD: in every AArch64 CPU
#endif
    return k;
  }();
  return list;
}

namespace
{
std::atomic<const KernelSet*> gCurrent{nullptr};
}

const KernelSet& current()
{
  const KernelSet* k = gCurrent.load(std::memory_order_relaxed);
  if(!k)
  {
    k = &available().back();
    gCurrent.store(k, std::memory_order_relaxed);
  }
  return *k;
}

bool select(const char* name)
{
  for(const KernelSet& k : available())
    if(std::strcmp(k.name, name) == 0)
    {
      gCurrent.store(&k, std::memory_order_relaxed);
      return true;
    }
  return false;
}
}  // namespace eeball::patch_kernels
