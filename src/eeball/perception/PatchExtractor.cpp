#include "eeball/perception/PatchExtractor.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#elif defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#endif

#include <opencv2/imgproc.hpp>


namespace eeball
{
namespace
{
std::atomic<bool> gUseReference{false};

int16_t fixedWeight(float w) { return static_cast<int16_t>(std::clamp<long>(std::lrint(w * 2048.f), -32768, 32767)); }
}  // namespace

void PatchExtractor::setUseReference(bool reference) { gUseReference.store(reference, std::memory_order_relaxed); }
bool PatchExtractor::useReference() { return gUseReference.load(std::memory_order_relaxed); }

const PatchExtractor::LinearTable& PatchExtractor::linearTable(int n)
{
  LinearTable& t = linear_[static_cast<size_t>(n)];
  if(t.ready)
    return t;
  // cv::resize(INTER_LINEAR) from n to 32 (hal::resize's table set-up; 8U: fixed point, 11 bits)
  const double scale = 1. / (static_cast<double>(BallPatch::side) / n);
  for(int d = 0; d < BallPatch::side; ++d)
  {
    float f = static_cast<float>((d + 0.5) * scale - 0.5);
    int s = static_cast<int>(std::floor(f));
    f -= static_cast<float>(s);
    // rows: the weights of the unclamped position, the row indices clipped (resizeGeneric_Invoker)
    t.b0[d] = fixedWeight(1.f - f);
    t.b1[d] = fixedWeight(f);
    // columns: positions outside are clamped with weight 0 (xmin / xmax)
    int sx = s;
    float fx = f;
    if(sx < 0)
      fx = 0.f, sx = 0;
    if(sx + 1 >= n)
      fx = 0.f, sx = n - 1;
    t.a0[d] = fixedWeight(1.f - fx);
    t.a1[d] = fixedWeight(fx);
    t.ofs0[d] = static_cast<int16_t>(sx);
    t.ofs1[d] = static_cast<int16_t>(std::min(sx + 1, n - 1));
    t.row0[d] = static_cast<int16_t>(std::clamp(s, 0, n - 1));
    t.row1[d] = static_cast<int16_t>(std::clamp(s + 1, 0, n - 1));
    auto half = [](int i, bool second) { return static_cast<uint8_t>((i >= 16) == second ? (i & 15) : 0x80); };
    t.lo0[d] = half(t.ofs0[d], false), t.hi0[d] = half(t.ofs0[d], true);
    t.lo1[d] = half(t.ofs1[d], false), t.hi1[d] = half(t.ofs1[d], true);
  }
  t.ready = true;
  return t;
}

namespace
{
constexpr int kSide = BallPatch::side;

// The hand-written kernels of extractBox. The enlarging path's horizontal pass for one plane of one sampled row (cv::resize
// INTER_LINEAR): hor[dx] = (line[ofs0[dx]] * a0[dx] + line[ofs1[dx]] * a1[dx]) >> 4, dx 0..31,
// line holding n < 32 samples (0..255; 32 readable). The scalar kernel is the reference; the SIMD
// ones gather with byte shuffles (both halves of the row, 0 from the other half) and multiply the
// pairs with pmaddwd, which gives the same int32 sums.
using HorizontalPass = void (*)(const int16_t* line, const PatchExtractor::LinearTable& t, int16_t* hor);

void horizontalScalar(const int16_t* line, const PatchExtractor::LinearTable& t, int16_t* hor)
{
  for(int dx = 0; dx < kSide; ++dx)
    hor[dx] = static_cast<int16_t>((line[t.ofs0[dx]] * t.a0[dx] + line[t.ofs1[dx]] * t.a1[dx]) >> 4);
}

/// 32 pixels of planar Y, Cr, Cb to interleaved RGB: OpenCV's YCrCb2RGB_i<uchar> (yuv_shift 14;
/// CR2RI, CR2GI, CB2GI, CB2BI), i.e. cv::cvtColor(COLOR_YCrCb2RGB). Planar int arithmetic that
/// the compiler vectorises, then one interleaving pass.
void convertRowScalar(const int16_t* y, const int16_t* cr, const int16_t* cb, uint8_t* out)
{
  uint8_t r[kSide], g[kSide], b[kSide];
  constexpr int half = 1 << 13;
  for(int i = 0; i < kSide; ++i)
  {
    const int vr = cr[i] - 128, vb = cb[i] - 128;
    r[i] = static_cast<uint8_t>(std::clamp(y[i] + ((vr * 22987 + half) >> 14), 0, 255));
    g[i] = static_cast<uint8_t>(std::clamp(y[i] + ((vb * -5636 + vr * -11698 + half) >> 14), 0, 255));
    b[i] = static_cast<uint8_t>(std::clamp(y[i] + ((vb * 29049 + half) >> 14), 0, 255));
  }
  for(int i = 0; i < kSide; ++i, out += 3)
    out[0] = r[i], out[1] = g[i], out[2] = b[i];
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
__attribute__((target("ssse3"))) void convertRowSsse3(const int16_t* y, const int16_t* cr, const int16_t* cb,
                                                     uint8_t* out)
{
  const __m128i c128 = _mm_set1_epi16(128), one = _mm_set1_epi16(1);
  const __m128i wr = _mm_set1_epi32((8192 << 16) | 22987);             // (vr, 1) . (22987, 8192)
  const __m128i wb = _mm_set1_epi32((8192 << 16) | 29049);             // (vb, 1) . (29049, 8192)
  const __m128i wg = _mm_set1_epi32(static_cast<int>((static_cast<uint32_t>(-11698 & 0xffff) << 16) |
                                                     static_cast<uint32_t>(-5636 & 0xffff)));  // (vb, vr)
  const __m128i half = _mm_set1_epi32(8192);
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
      const __m128i dr = _mm_packs_epi32(_mm_srai_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(vr, one), wr), 14),
                                         _mm_srai_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(vr, one), wr), 14));
      const __m128i db = _mm_packs_epi32(_mm_srai_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(vb, one), wb), 14),
                                         _mm_srai_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(vb, one), wb), 14));
      const __m128i dg = _mm_packs_epi32(
          _mm_srai_epi32(_mm_add_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(vb, vr), wg), half), 14),
          _mm_srai_epi32(_mm_add_epi32(_mm_madd_epi16(_mm_unpackhi_epi16(vb, vr), wg), half), 14));
      r16[q] = _mm_add_epi16(Y, dr);
      g16[q] = _mm_add_epi16(Y, dg);
      b16[q] = _mm_add_epi16(Y, db);
    }
    planes[0][k / 16] = _mm_packus_epi16(r16[0], r16[1]);
    planes[1][k / 16] = _mm_packus_epi16(g16[0], g16[1]);
    planes[2][k / 16] = _mm_packus_epi16(b16[0], b16[1]);
  }
  // 16 pixels -> 48 bytes: output byte p takes channel p % 3 of pixel p / 3
  static constexpr auto masks = [] {
    std::array<std::array<std::array<uint8_t, 16>, 3>, 3> m{};  // [output block][channel][byte]
    for(int b = 0; b < 3; ++b)
      for(int c = 0; c < 3; ++c)
        for(int k = 0; k < 16; ++k)
        {
          const int p = 16 * b + k;
          m[b][c][k] = p % 3 == c ? static_cast<uint8_t>(p / 3) : 0x80;
        }
    return m;
  }();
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
#endif

/// One sampled row of a box whose samples are pixels x0 .. x0 + n - 1 (all inside the image):
/// planar Y, Cr (= V), Cb (= U); Y at stride 2, each pixel pair's U and V for both its pixels.
using SampleContiguous = void (*)(const uint8_t* row, int rowBytes, int x0, int n, int16_t* y, int16_t* cr,
                                  int16_t* cb);

void sampleContiguousFrom(const uint8_t* row, int x0, int from, int n, int16_t* y, int16_t* cr, int16_t* cb)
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

void sampleContiguousScalar(const uint8_t* row, int, int x0, int n, int16_t* y, int16_t* cr, int16_t* cb)
{
  sampleContiguousFrom(row, x0, 0, n, y, cr, cb);
}

#if defined(__x86_64__) || defined(__i386__)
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
#endif

/// The samples of a box whose columns are not consecutive pixels (cell between 1 and 2 px), in
/// groups of 8: every sample of a group lies in the 48 bytes from the group's first pixel pair,
/// and its Y, V and U are picked (and widened to int16) by byte shuffles with masks made once per
/// box. Groups that would read past the row or hold a sample outside the image: ok = false.
struct SampleGroup
{
  int first = 0;   ///< byte offset of the group's first pixel pair in the row
  bool ok = false;
  std::array<std::array<std::array<uint8_t, 16>, 3>, 3> mask{};  ///< [plane Y, V, U][16-byte block]
};
using SampleGroups = void (*)(const uint8_t* row, const SampleGroup* groups, int count, int16_t* y, int16_t* cr,
                              int16_t* cb);

#if defined(__x86_64__) || defined(__i386__)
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

using ConvertRow = void (*)(const int16_t* y, const int16_t* cr, const int16_t* cb, uint8_t* out);

/// The hand-written parts of extractBox, one set per instruction set (the scalar set is the reference).
struct PatchKernels
{
  const char* name;
  SampleContiguous sampleContiguous;
  SampleGroups sampleGroups;  ///< none: the scalar loop
  HorizontalPass horizontalPass;
  ConvertRow convertRow;
  bool supported;
};

const std::vector<PatchKernels>& kernelList()
{
  static const std::vector<PatchKernels> list = [] {
    std::vector<PatchKernels> k{{"scalar", sampleContiguousScalar, nullptr, horizontalScalar, convertRowScalar, true}};
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    k.push_back({"ssse3", sampleContiguousSsse3, sampleGroupsSsse3, horizontalSsse3, convertRowSsse3, __builtin_cpu_supports("ssse3") != 0});
#endif
#if defined(EEBALL_PATCH_AVX2_CLONE) && defined(__x86_64__)
    k.push_back({"avx2", sampleContiguousSsse3, sampleGroupsSsse3, horizontalAvx2, convertRowSsse3, __builtin_cpu_supports("avx2") != 0});
#endif
    std::erase_if(k, [](const PatchKernels& x) { return !x.supported; });
    return k;
  }();
  return list;
}

std::atomic<const PatchKernels*> gKernels{nullptr};

const PatchKernels& kernels()
{
  const PatchKernels* k = gKernels.load(std::memory_order_relaxed);
  if(!k)
  {
    k = &kernelList().back();  // the best this machine runs
    gKernels.store(k, std::memory_order_relaxed);
  }
  return *k;
}

/// sum[ox] += the M samples of block ox
template<int M> inline void addBlocks(const int16_t* line, int* sum)
{
  for(int ox = 0; ox < kSide; ++ox)
  {
    int acc = 0;
    for(int i = 0; i < M; ++i)
      acc += line[ox * M + i];
    sum[ox] += acc;
  }
}

/// cvRound(float): round to nearest, ties to even (the current rounding mode), as saturate_cast<uchar>(float)
inline int roundHalfEven(float v)
{
#if defined(__SSE__) || defined(_M_X64)
  return _mm_cvtss_si32(_mm_set_ss(v));
#else
  return static_cast<int>(std::lrint(v));
#endif
}
}  // namespace

#if defined(EEBALL_PATCH_AVX2_CLONE) && defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__)
// a build with the AVX2 level (EEBALL_CNN_MAX_LEVEL avx2, CMake sets the define) and generic x86-64 flags:
// an AVX2 variant chosen at load time (the NAO build has no AVX anywhere, build.no_avx)
__attribute__((target_clones("avx2", "default")))
#endif
void PatchExtractor::extractBox(const Image& image, int x0, int y0, int s, BallPatch& patch)
{
  patch.originX = static_cast<float>(x0);
  patch.originY = static_cast<float>(y0);
  patch.size = static_cast<float>(s);
  const int w = image.width(), h = image.height();
  const int16_t fill = static_cast<int16_t>(std::clamp(params.fillValue, 0, 255));
  const int m = std::clamp(s / kSide, 1, 4);
  const int n = s < kSide ? s : kSide * m;
  const double cell = static_cast<double>(s) / n;
  const bool haveImage = !image.yuyv.empty() && image.yuyv.type() == CV_8UC2;
  // per sampled column: the byte offset of its Y and of its pixel pair, -1 outside the image
  int yOfs[4 * kSide], pairOfs[4 * kSide];
  for(int i = 0; i < n; ++i)
  {
    const int ix = x0 + static_cast<int>(std::floor((i + 0.5) * cell));
    const bool inside = ix >= 0 && ix < w;
    pairOfs[i] = inside ? 4 * (ix >> 1) : -1;
    yOfs[i] = inside ? 4 * (ix >> 1) + ((ix & 1) << 1) : -1;
  }
  const bool contiguous = s == n && x0 >= 0 && x0 + n <= w;  // cell = 1 px, columns inside
  const PatchKernels& kernel = kernels();
  // otherwise, with cell < 2 px, groups of 8 samples by shuffles (the rest by the scalar loop)
  SampleGroup groups[4 * kSide / 8];
  int groupCount = 0;
  if(!contiguous && haveImage && kernel.sampleGroups && cell < 2.0 && n % 8 == 0)
  {
    groupCount = n / 8;
    for(int g = 0; g < groupCount; ++g)
    {
      SampleGroup& q = groups[g];
      q.first = pairOfs[8 * g];
      q.ok = q.first >= 0 && pairOfs[8 * g + 7] >= 0 && q.first + 48 <= 2 * w;
      for(int k = 0; k < 8 && q.ok; ++k)
      {
        const int ofs[3] = {yOfs[8 * g + k] - q.first, pairOfs[8 * g + k] + 3 - q.first, pairOfs[8 * g + k] + 1 - q.first};
        for(int c = 0; c < 3; ++c)
        {
          q.ok = q.ok && ofs[c] >= 0 && ofs[c] < 48;
          for(int b = 0; b < 3; ++b)
          {
            q.mask[c][b][2 * k] = ofs[c] / 16 == b ? static_cast<uint8_t>(ofs[c] % 16) : 0x80;
            q.mask[c][b][2 * k + 1] = 0x80;
          }
        }
      }
    }
  }
  // one sampled row, planar Y, Cr (= V), Cb (= U); outside (fill, 128, 128)
  auto sampleRow = [&](int j, int16_t* y, int16_t* cr, int16_t* cb) {
    const int iy = y0 + static_cast<int>(std::floor((j + 0.5) * cell));
    if(!haveImage || iy < 0 || iy >= h)
    {
      std::fill(y, y + n, fill);
      std::fill(cr, cr + n, int16_t(128));
      std::fill(cb, cb + n, int16_t(128));
      return;
    }
    const uint8_t* row = image.yuyv.ptr<uint8_t>(iy);
    if(contiguous)
    {
      kernel.sampleContiguous(row, 2 * w, x0, n, y, cr, cb);
      return;
    }
    if(groupCount)
      kernel.sampleGroups(row, groups, groupCount, y, cr, cb);
    for(int i = 0; i < n; ++i)
      if(groupCount && groups[i / 8].ok)
        i += 7;  // done by the shuffles
      else if(pairOfs[i] < 0)
        y[i] = fill, cr[i] = 128, cb[i] = 128;
      else
      {
        const uint8_t* pair = row + pairOfs[i];
        y[i] = row[yOfs[i]];
        cr[i] = pair[3];
        cb[i] = pair[1];
      }
  };
  uint8_t* dst = patch.rgb.data();
  const ConvertRow convertRow = kernel.convertRow;
  if(n == kSide)
  {
    int16_t y[kSide], cr[kSide], cb[kSide];
    for(int j = 0; j < kSide; ++j, dst += 3 * kSide)
    {
      sampleRow(j, y, cr, cb);
      convertRow(y, cr, cb, dst);
    }
  }
  else if(n > kSide)
  {
    // cv::resize(INTER_AREA) at the integer factor m (resizeAreaFast): 2x2 as (sum + 2) >> 2,
    // larger factors as cvRound(sum * (1.f / area))
    const float inv = 1.f / static_cast<float>(m * m);
    int16_t line[3][4 * kSide];
    int sum[3][kSide];
    int16_t avg[3][kSide];
    for(int oy = 0; oy < kSide; ++oy, dst += 3 * kSide)
    {
      std::memset(sum, 0, sizeof(sum));
      for(int k = 0; k < m; ++k)
      {
        sampleRow(oy * m + k, line[0], line[1], line[2]);
        for(int p = 0; p < 3; ++p)
          switch(m)
          {
            case 2: addBlocks<2>(line[p], sum[p]); break;
            case 3: addBlocks<3>(line[p], sum[p]); break;
            default: addBlocks<4>(line[p], sum[p]); break;
          }
      }
      for(int p = 0; p < 3; ++p)
        if(m == 2)
          for(int ox = 0; ox < kSide; ++ox)
            avg[p][ox] = static_cast<int16_t>((sum[p][ox] + 2) >> 2);
        else
          for(int ox = 0; ox < kSide; ++ox)
            avg[p][ox] = static_cast<int16_t>(std::clamp(roundHalfEven(static_cast<float>(sum[p][ox]) * inv), 0, 255));
      convertRow(avg[0], avg[1], avg[2], dst);
    }
  }
  else
  {
    // cv::resize(INTER_LINEAR) enlarging n x n to 32 x 32 (8U fixed point, 11-bit weights): the
    // horizontal pass per sampled row in int (kept >> 4, as VResizeLinear<uchar> uses it), the
    // vertical pass ((b0 * (h0 >> 4)) >> 16) + ((b1 * (h1 >> 4)) >> 16) + 2) >> 2
    const LinearTable& t = linearTable(n);
    int16_t hor[3][kSide][kSide];  // [plane][sampled row][dx], h >> 4
    int16_t line[3][kSide] = {};   // n < 32 samples (the rest read by the kernels, never used)
    for(int j = 0; j < n; ++j)
    {
      sampleRow(j, line[0], line[1], line[2]);
      for(int p = 0; p < 3; ++p)
        kernel.horizontalPass(line[p], t, hor[p][j]);
    }
    int16_t out[3][kSide];
    for(int dy = 0; dy < kSide; ++dy, dst += 3 * kSide)
    {
      const int b0 = t.b0[dy], b1 = t.b1[dy];
      for(int p = 0; p < 3; ++p)
      {
        const int16_t* h0 = hor[p][t.row0[dy]];
        const int16_t* h1 = hor[p][t.row1[dy]];
        for(int dx = 0; dx < kSide; ++dx)
          out[p][dx] = static_cast<int16_t>(std::clamp((((b0 * h0[dx]) >> 16) + ((b1 * h1[dx]) >> 16) + 2) >> 2, 0, 255));
      }
      convertRow(out[0], out[1], out[2], dst);
    }
  }
}

void PatchExtractor::extractBoxReference(const Image& image, int x0, int y0, int s, BallPatch& patch)
{
  patch.originX = static_cast<float>(x0);
  patch.originY = static_cast<float>(y0);
  patch.size = static_cast<float>(s);
  const int w = image.width(), h = image.height();
  const uint8_t fill = static_cast<uint8_t>(std::clamp(params.fillValue, 0, 255));
  // The box is sampled at n x n points (pixel nearest to each cell centre): n = s below 32 px
  // (then enlarged bilinearly), else n = 32 * m with m = min(4, s / 32) (then averaged m x m,
  // an exact integer area reduction). YUV is resampled and converted to RGB at 32 x 32 (the
  // full-range BT.601 conversion is affine, so averaging commutes with it up to rounding).
  const int m = std::clamp(s / BallPatch::side, 1, 4);
  const int n = s < BallPatch::side ? s : BallPatch::side * m;
  const double cell = static_cast<double>(s) / n;
  // reused buffer (n <= 128): no allocation per patch
  if(boxBuffer.size() < static_cast<size_t>(n) * n * 3)
    boxBuffer.resize(static_cast<size_t>(BallPatch::side * 4) * BallPatch::side * 4 * 3);
  cv::Mat box(n, n, CV_8UC3, boxBuffer.data());
  const bool haveImage = !image.yuyv.empty() && image.yuyv.type() == CV_8UC2;
  xs.resize(n);
  for(int i = 0; i < n; ++i)
    xs[i] = x0 + static_cast<int>(std::floor((i + 0.5) * cell));
  for(int j = 0; j < n; ++j)
  {
    uint8_t* out = box.ptr<uint8_t>(j);
    const int iy = y0 + static_cast<int>(std::floor((j + 0.5) * cell));
    if(!haveImage || iy < 0 || iy >= h)
    {
      for(int i = 0; i < n; ++i, out += 3)
      {
        out[0] = fill;
        out[1] = 128;
        out[2] = 128;
      }
      continue;
    }
    const uint8_t* row = image.yuyv.ptr<uint8_t>(iy);
    for(int i = 0; i < n; ++i, out += 3)
    {
      const int ix = xs[i];
      if(ix < 0 || ix >= w)
      {
        out[0] = fill;
        out[1] = 128;
        out[2] = 128;
      }
      else
      {
        const uint8_t* pair = row + 4 * (ix >> 1);
        out[0] = pair[(ix & 1) << 1];
        out[1] = pair[3];  // Y, Cr (= V), Cb (= U): OpenCV's YCrCb order
        out[2] = pair[1];
      }
    }
  }
  cv::Mat dst(BallPatch::side, BallPatch::side, CV_8UC3, patch.rgb.data());
  if(n == BallPatch::side)
    cv::cvtColor(box, dst, cv::COLOR_YCrCb2RGB);
  else
  {
    cv::resize(box, yuv32, cv::Size(BallPatch::side, BallPatch::side), 0, 0,
               n > BallPatch::side ? cv::INTER_AREA : cv::INTER_LINEAR);
    cv::cvtColor(yuv32, dst, cv::COLOR_YCrCb2RGB);
  }
}

void PatchExtractor::boxes(const BallCandidates& candidates, BallPatches& out) const
{
  out.patches.resize(candidates.candidates.size());
  for(size_t i = 0; i < candidates.candidates.size(); ++i)
  {
    const BallCandidate& c = candidates.candidates[i];
    const float side = 2.f * params.patchScale * (std::isfinite(c.radius) ? c.radius : 0.f);
    const int s = std::clamp(static_cast<int>(std::lround(side)), std::max(2, params.minBoxSize), 4096);
    BallPatch& p = out.patches[i];
    p.originX = static_cast<float>(std::lround(c.x - 0.5f * s));
    p.originY = static_cast<float>(std::lround(c.y - 0.5f * s));
    p.size = static_cast<float>(s);
    p.candidateIndex = static_cast<int>(i);
  }
}

void PatchExtractor::cut(const Image& image, BallPatch& patch)
{
  // the box is integer (boxes()): origin and side convert back exactly
  const int x0 = static_cast<int>(patch.originX), y0 = static_cast<int>(patch.originY), s = static_cast<int>(patch.size);
  if(useReference())
    extractBoxReference(image, x0, y0, s, patch);
  else
    extractBox(image, x0, y0, s, patch);
}

std::vector<const char*> PatchExtractor::kernelSets()
{
  std::vector<const char*> names;
  for(const PatchKernels& k : kernelList())
    names.push_back(k.name);
  return names;
}

bool PatchExtractor::setKernelSet(const char* name)
{
  for(const PatchKernels& k : kernelList())
    if(std::strcmp(k.name, name) == 0)
    {
      gKernels.store(&k, std::memory_order_relaxed);
      return true;
    }
  return false;
}

const char* PatchExtractor::kernelSet() { return kernels().name; }

void PatchExtractor::extract(const Image& image, const BallCandidates& candidates, BallPatches& out)
{
  boxes(candidates, out);
  out.cutPixels = nullptr;
  out.hasPixels.clear();
  for(BallPatch& p : out.patches)
    cut(image, p);
}
}  // namespace eeball
