#include "eeball/perception/PatchExtractor.h"

#include "eeball/perception/PatchKernels.h"

#include <algorithm>
#include <cmath>
#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif

#include <opencv2/imgproc.hpp>


namespace eeball
{
namespace
{
int16_t fixedWeight(float w) { return static_cast<int16_t>(std::clamp<long>(std::lrint(w * 2048.f), -32768, 32767)); }
}  // namespace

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
using patch_kernels::SampleGroup;
using patch_kernels::SampleGroupNv12;

/// sum[ox] (+)= the M samples of block ox; FIRST: the first sampled row of the block assigns (no
/// clearing of the sums before it)
template<int M, bool FIRST> inline void addBlocks(const int16_t* line, int* sum)
{
#if defined(__SSE2__) || defined(_M_X64)
  if constexpr(M == 2 || M == 4)
  {
    // pmaddwd by ones: the sums of neighbouring samples (0..255 each) as int32; M = 4 adds
    // neighbouring pair sums, gathered by even and odd lanes
    const __m128i ones = _mm_set1_epi16(1);
    for(int ox = 0; ox < kSide; ox += 4)
    {
      __m128i v;
      if constexpr(M == 2)
        v = _mm_madd_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(line + 2 * ox)), ones);
      else
      {
        const __m128 a = _mm_castsi128_ps(_mm_madd_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(line + 4 * ox)), ones));
        const __m128 b = _mm_castsi128_ps(_mm_madd_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(line + 4 * ox + 8)), ones));
        v = _mm_add_epi32(_mm_castps_si128(_mm_shuffle_ps(a, b, 0x88)), _mm_castps_si128(_mm_shuffle_ps(a, b, 0xDD)));
      }
      __m128i* out = reinterpret_cast<__m128i*>(sum + ox);
      _mm_storeu_si128(out, FIRST ? v : _mm_add_epi32(_mm_loadu_si128(out), v));
    }
    return;
  }
#endif
  for(int ox = 0; ox < kSide; ++ox)
  {
    int acc = 0;
    for(int i = 0; i < M; ++i)
      acc += line[ox * M + i];
    sum[ox] = FIRST ? acc : sum[ox] + acc;
  }
}

template<int M> inline void addBlocks(const int16_t* line, int* sum, bool first)
{
  if(first)
    addBlocks<M, true>(line, sum);
  else
    addBlocks<M, false>(line, sum);
}

/// cvRound(float): round to nearest, ties to even (the current rounding mode), as saturate_cast<uchar>(float)
inline int roundHalfEven(float v)
{
#if defined(__SSE2__) || defined(_M_X64)
  return _mm_cvtss_si32(_mm_set_ss(v));
#else
  return static_cast<int>(std::lrint(v));
#endif
}
/// avg[ox] = clamp(cvRound(sum[ox] * inv), 0, 255) for the 32 blocks of a row. SSE2 (every x86-64):
/// cvtps2dq rounds as cvRound does (the current mode, ties to even), so 4 blocks per instruction
/// give the scalar loop's values; the saturating packs clamp. Where the compiler vectorises the
/// rest of extractBox it cannot vectorise the scalar rounding intrinsic, hence by hand.
inline void averageBlocks(const int* sum, float inv, int16_t* avg)
{
#if defined(__SSE2__) || defined(_M_X64)
  const __m128 k = _mm_set1_ps(inv);
  for(int ox = 0; ox < kSide; ox += 8)
  {
    const __m128i a = _mm_cvtps_epi32(_mm_mul_ps(_mm_cvtepi32_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(sum + ox))), k));
    const __m128i b = _mm_cvtps_epi32(_mm_mul_ps(_mm_cvtepi32_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(sum + ox + 4))), k));
    const __m128i v = _mm_min_epi16(_mm_max_epi16(_mm_packs_epi32(a, b), _mm_setzero_si128()), _mm_set1_epi16(255));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(avg + ox), v);
  }
#else
  for(int ox = 0; ox < kSide; ++ox)
    avg[ox] = static_cast<int16_t>(std::clamp(roundHalfEven(static_cast<float>(sum[ox]) * inv), 0, 255));
#endif
}
}  // namespace

namespace
{
/// The box's n x n samples (sampleRow(j, y, cr, cb): sampled row j as planar Y, Cr, Cb) resampled
/// to 32 x 32 and converted to RGB into dst; one body for both image layouts, inlined into each
/// of extractBox's clones.
template<class SampleRow>
[[gnu::always_inline]] inline void resampleBox(SampleRow& sampleRow, int n, int m, const patch_kernels::KernelSet& kernel,
                                               const PatchExtractor::LinearTable* table, uint8_t* dst)
{
  const patch_kernels::ConvertRow convertRow = kernel.convertRow;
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
      for(int k = 0; k < m; ++k)
      {
        sampleRow(oy * m + k, line[0], line[1], line[2]);
        for(int p = 0; p < 3; ++p)
          switch(m)
          {
            case 2: addBlocks<2>(line[p], sum[p], k == 0); break;
            case 3: addBlocks<3>(line[p], sum[p], k == 0); break;
            default: addBlocks<4>(line[p], sum[p], k == 0); break;
          }
      }
      for(int p = 0; p < 3; ++p)
        if(m == 2)
          for(int ox = 0; ox < kSide; ++ox)
            avg[p][ox] = static_cast<int16_t>((sum[p][ox] + 2) >> 2);
        else
          averageBlocks(sum[p], inv, avg[p]);
      convertRow(avg[0], avg[1], avg[2], dst);
    }
  }
  else
  {
    // cv::resize(INTER_LINEAR) enlarging n x n to 32 x 32 (8U fixed point, 11-bit weights): the
    // horizontal pass per sampled row in int (kept >> 4, as VResizeLinear<uchar> uses it), the
    // vertical pass ((b0 * (h0 >> 4)) >> 16) + ((b1 * (h1 >> 4)) >> 16) + 2) >> 2
    const PatchExtractor::LinearTable& t = *table;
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
  const bool nv12 = image.isNv12();
  const bool haveImage = image.hasPixels();
  // per sampled column: the byte offset of its Y and of its pixel pair (NV12: of its block's U V
  // pair in the UV row), -1 outside the image
  int yOfs[4 * kSide], pairOfs[4 * kSide];
  for(int i = 0; i < n; ++i)
  {
    const int ix = x0 + static_cast<int>(std::floor((i + 0.5) * cell));
    const bool inside = ix >= 0 && ix < w;
    if(nv12)
    {
      pairOfs[i] = inside ? ix & ~1 : -1;
      yOfs[i] = inside ? ix : -1;
    }
    else
    {
      pairOfs[i] = inside ? 4 * (ix >> 1) : -1;
      yOfs[i] = inside ? 4 * (ix >> 1) + ((ix & 1) << 1) : -1;
    }
  }
  const bool contiguous = s == n && x0 >= 0 && x0 + n <= w;  // cell = 1 px, columns inside
  const patch_kernels::KernelSet& kernel = patch_kernels::current();
  const LinearTable* table = n < kSide ? &linearTable(n) : nullptr;
  uint8_t* dst = patch.rgb.data();
  // a sampled row outside the image: (fill, 128, 128)
  auto fillRow = [&](int16_t* y, int16_t* cr, int16_t* cb) {
    std::fill(y, y + n, fill);
    std::fill(cr, cr + n, int16_t(128));
    std::fill(cb, cb + n, int16_t(128));
  };
  if(nv12)
  {
    // NV12: the Y row of the sample and the UV row of its 2 x 2 blocks, each width bytes
    SampleGroupNv12 groups[4 * kSide / 8];
    const int groupCount = !contiguous && haveImage && kernel.sampleGroupsNv12 && cell < 2.0
                               ? patch_kernels::planGroupsNv12(yOfs, pairOfs, n, w, groups)
                               : 0;
    const bool allGroups =
        groupCount > 0 && std::all_of(groups, groups + groupCount, [](const SampleGroupNv12& g) { return g.ok; });
    auto sampleRow = [&](int j, int16_t* y, int16_t* cr, int16_t* cb) {
      const int iy = y0 + static_cast<int>(std::floor((j + 0.5) * cell));
      if(!haveImage || iy < 0 || iy >= h)
        return fillRow(y, cr, cb);
      const uint8_t* yRow = image.nv12Y.ptr<uint8_t>(iy);
      const uint8_t* uvRow = image.nv12UV.ptr<uint8_t>(iy >> 1);
      if(contiguous)
        return kernel.sampleContiguousNv12(yRow, uvRow, w, x0, n, y, cr, cb);
      if(groupCount)
        kernel.sampleGroupsNv12(yRow, uvRow, groups, groupCount, y, cr, cb);
      if(allGroups)
        return;
      for(int i = 0; i < n; ++i)
        if(groupCount && groups[i / 8].ok)
          i += 7;  // done by the shuffles
        else if(pairOfs[i] < 0)
          y[i] = fill, cr[i] = 128, cb[i] = 128;
        else
        {
          y[i] = yRow[yOfs[i]];
          cr[i] = uvRow[pairOfs[i] + 1];
          cb[i] = uvRow[pairOfs[i]];
        }
    };
    resampleBox(sampleRow, n, m, kernel, table, dst);
    return;
  }
  // otherwise, with cell < 2 px, groups of 8 samples by shuffles (the rest by the scalar loop)
  SampleGroup groups[4 * kSide / 8];
  const int groupCount = !contiguous && haveImage && kernel.sampleGroups && cell < 2.0
                             ? patch_kernels::planGroups(yOfs, pairOfs, n, 2 * w, groups)
                             : 0;
  // every sample done by the shuffles (a box inside the image): no per-sample loop after them
  const bool allGroups = groupCount > 0 && std::all_of(groups, groups + groupCount, [](const SampleGroup& g) { return g.ok; });
  // one sampled row, planar Y, Cr (= V), Cb (= U); outside (fill, 128, 128)
  auto sampleRow = [&](int j, int16_t* y, int16_t* cr, int16_t* cb) {
    const int iy = y0 + static_cast<int>(std::floor((j + 0.5) * cell));
    if(!haveImage || iy < 0 || iy >= h)
      return fillRow(y, cr, cb);
    const uint8_t* row = image.yuyv.ptr<uint8_t>(iy);
    if(contiguous)
    {
      kernel.sampleContiguous(row, 2 * w, x0, n, y, cr, cb);
      return;
    }
    if(groupCount)
      kernel.sampleGroups(row, groups, groupCount, y, cr, cb);
    if(allGroups)
      return;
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
  resampleBox(sampleRow, n, m, kernel, table, dst);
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
  const bool haveImage = image.hasPixels();
  const bool nv12 = image.isNv12();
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
    const uint8_t* row = nv12 ? image.nv12Y.ptr<uint8_t>(iy) : image.yuyv.ptr<uint8_t>(iy);
    const uint8_t* uvRow = nv12 ? image.nv12UV.ptr<uint8_t>(iy / 2) : nullptr;
    for(int i = 0; i < n; ++i, out += 3)
    {
      const int ix = xs[i];
      if(ix < 0 || ix >= w)
      {
        out[0] = fill;
        out[1] = 128;
        out[2] = 128;
      }
      else if(nv12)
      {
        const uint8_t* pair = uvRow + 2 * (ix / 2);  // the U V of the pixel's 2 x 2 block
        out[0] = row[ix];
        out[1] = pair[1];  // Cr = V
        out[2] = pair[0];  // Cb = U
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
  extractBox(image, x0, y0, s, patch);
}

std::vector<const char*> PatchExtractor::kernelSets()
{
  std::vector<const char*> names;
  for(const patch_kernels::KernelSet& k : patch_kernels::available())
    names.push_back(k.name);
  return names;
}

bool PatchExtractor::setKernelSet(const char* name) { return patch_kernels::select(name); }

const char* PatchExtractor::kernelSet() { return patch_kernels::current().name; }

void PatchExtractor::extract(const Image& image, const BallCandidates& candidates, BallPatches& out)
{
  boxes(candidates, out);
  out.cutPixels = nullptr;
  out.hasPixels.clear();
  for(BallPatch& p : out.patches)
    cut(image, p);
}
}  // namespace eeball
