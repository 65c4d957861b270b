// Kernel-vs-reference checks for one SIMD level. Included by cnn_kernel_<level>.cpp, which are
// compiled with that level's flags. Deliberately free of std:: templates (see Kernels.h).
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "eeball/cnn/src/Kernels.h"
#include "eeball/cnn/Reference.h"

namespace kt
{
namespace // internal linkage: each level's copy stays its own (no ODR merging across ISAs)
{
struct Rng
{
  std::uint64_t s;
  float next(float lo, float hi)
  {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return lo + (hi - lo) * float((s >> 11) & 0xFFFFFF) / float(0x1000000);
  }
};

constexpr int kMax = 64 * 1024;
alignas(64) float A[kMax], Bf[kMax], C[kMax], D[kMax], Wt[kMax], Wk[kMax], Bias[1024];
int fails = 0, checks = 0;

void expectNear(float got, float want, const char* what, int i, double tol = 2e-5)
{
  ++checks;
  if(!(std::fabs(double(got) - want) <= tol * (1.0 + std::fabs(want))))
  {
    if(++fails <= 20)
      std::fprintf(stderr, "FAILED %s [%d]: simd %.7f ref %.7f\n", what, i, got, want);
  }
}

void fill(float* p, int n, Rng& r, float lo = -1.f, float hi = 1.f)
{
  for(int i = 0; i < n; ++i)
    p[i] = r.next(lo, hi);
}

// ---------------------------------------------------------------- depthwise
template <class V, int HI, int CIN, int CS, int DM>
void testDepthwise(Rng& r)
{
  constexpr int HO = HI / 2, ND = CIN * DM;
  fill(A, HI * HI * CIN, r, -2.f, 2.f);                 // NHWC input
  fill(Wk, 9 * CIN * DM, r);                            // Keras [3][3][C][DM]
  for(int i = 0; i < (HI + 1) * (HI + 1) * CS; ++i)
    Bf[i] = 0.f;
  for(int y = 0; y < HI; ++y)
    for(int x = 0; x < HI; ++x)
      for(int c = 0; c < CIN; ++c)
        Bf[(y * (HI + 1) + x) * CS + c] = A[(y * HI + x) * CIN + c];
  for(int q = 0; q < CIN / 4; ++q)
    for(int m = 0; m < DM; ++m)
      for(int l = 0; l < 4; ++l)
        for(int tap = 0; tap < 9; ++tap)
          Wt[tap * ND + (q * DM + m) * 4 + l] = Wk[(tap * CIN + 4 * q + l) * DM + m];
  eeball::cnn::kernels::depthwise<V, HI, CIN, CS, DM>(Bf, Wt, C);
  eeball::cnn::ref::depthwise3x3s2(A, HI, HI, CIN, DM, Wk, D);
  for(int p = 0; p < HO * HO; ++p)
    for(int q = 0; q < CIN / 4; ++q)
      for(int m = 0; m < DM; ++m)
        for(int l = 0; l < 4; ++l)
          expectNear(C[p * ND + (q * DM + m) * 4 + l], D[p * ND + (4 * q + l) * DM + m], "depthwise", p);
}

// ---------------------------------------------------------------- pointwise
/// Random pointwise case: input A [npix][inStride], Keras weights Wk [cin][cout] and Bias, the engine's
/// padded weights Wt [cin][ws] and bias (zero beyond cout), output C filled with a marker.
void pointwiseCase(Rng& r, int npix, int cin, int inStride, int cout, int ws, float* bias, int outSize)
{
  fill(A, npix * inStride, r, -2.f, 2.f);
  fill(Wk, cin * cout, r);
  fill(Bias, cout, r);
  for(int i = 0; i < cin * ws; ++i)
    Wt[i] = 0.f;
  for(int c = 0; c < cin; ++c)
    for(int o = 0; o < cout; ++o)
      Wt[c * ws + o] = Wk[c * cout + o];
  for(int o = 0; o < cout; ++o)
    bias[o] = Bias[o];
  for(int i = 0; i < outSize; ++i)
    C[i] = 12345.f;
}

/// The reference of a pointwiseCase into D [npix][cout]: 1x1 conv + bias + LeakyReLU.
void pointwiseReference(int npix, int cin, int inStride, int cout, float alpha)
{
  for(int p = 0; p < npix; ++p)
    for(int c = 0; c < cin; ++c)
      Bf[p * cin + c] = A[p * inStride + c];
  eeball::cnn::ref::pointwise(Bf, npix, cin, Wk, Bias, cout, D);
  eeball::cnn::ref::leakyRelu(D, npix * cout, alpha);
}

template <class V, int NPIX, int PW, int CIN, int IN_STRIDE, int COUT, int WS, int OUT_STRIDE, int OUT_ROWPIX>
void testPointwise(Rng& r)
{
  constexpr int NV = (COUT + V::W - 1) / V::W;
  const float alpha = r.next(0.f, 0.5f);
  alignas(64) float bias[256] = {};
  constexpr int rows = (NPIX + PW - 1) / PW + 1, outSize = rows * OUT_ROWPIX * OUT_STRIDE;
  pointwiseCase(r, NPIX, CIN, IN_STRIDE, COUT, WS, bias, outSize);
  eeball::cnn::kernels::pointwise<V, NPIX, PW, CIN, IN_STRIDE, COUT, WS, OUT_STRIDE, OUT_ROWPIX>(A, Wt, bias, alpha, C);
  pointwiseReference(NPIX, CIN, IN_STRIDE, COUT, alpha);
  for(int p = 0; p < NPIX; ++p)
  {
    const float* o = C + ((p / PW) * OUT_ROWPIX + p % PW) * OUT_STRIDE;
    for(int k = 0; k < COUT; ++k)
      expectNear(o[k], D[p * COUT + k], "pointwise", p);
    for(int k = COUT; k < NV * V::W; ++k)
      expectNear(o[k], 0.f, "pointwise padding lane", p);
  }
  // nothing outside the written pixels was touched
  int touched = 0;
  for(int y = 0; y < rows; ++y)
    for(int x = 0; x < OUT_ROWPIX; ++x)
    {
      const bool written = x < PW && y * PW + x < NPIX;
      if(!written && C[(y * OUT_ROWPIX + x) * OUT_STRIDE] != 12345.f)
        ++touched;
    }
  expectNear(float(touched), 0.f, "pointwise wrote outside its pixels", 0);
}

#if defined(__AVX2__) && defined(__FMA__)
// ---------------------------------------------------------------- pointwise, 8 * NVF + 4 outputs (AVX2)
template <int NPIX, int PW, int CIN, int IN_STRIDE, int NVF, int WS, int OUT_STRIDE, int OUT_ROWPIX>
void testPointwiseHalfTail(Rng& r)
{
  constexpr int COUT = 8 * NVF + 4;
  const float alpha = r.next(0.f, 0.5f);
  alignas(64) float bias[256] = {}, tailW[64][8] = {}, tailB[8] = {};
  constexpr int rows = NPIX / PW + 1, outSize = rows * OUT_ROWPIX * OUT_STRIDE;
  pointwiseCase(r, NPIX, CIN, IN_STRIDE, COUT, WS, bias, outSize);
  for(int o = 0; o < 4; ++o) // input-channel pairs, as BallNetwork.cpp packs them
  {
    for(int i = 0; i < CIN / 2; ++i)
      for(int l = 0; l < 2; ++l)
        tailW[i][2 * o + l] = Wk[(2 * i + l) * COUT + 8 * NVF + o];
    tailB[2 * o] = Bias[8 * NVF + o];
  }
  eeball::cnn::kernels::pointwiseHalfTail<NPIX, PW, CIN, IN_STRIDE, NVF, WS, OUT_STRIDE, OUT_ROWPIX>(A, Wt, bias, &tailW[0][0],
                                                                                           tailB, alpha, C);
  pointwiseReference(NPIX, CIN, IN_STRIDE, COUT, alpha);
  int touched = 0;
  for(int y = 0; y < rows; ++y)
    for(int x = 0; x < OUT_ROWPIX; ++x)
    {
      const float* o = C + (y * OUT_ROWPIX + x) * OUT_STRIDE;
      const int p = y * PW + x;
      if(x < PW && p < NPIX)
      {
        for(int k = 0; k < COUT; ++k)
          expectNear(o[k], D[p * COUT + k], "pointwiseHalfTail", p);
        for(int k = COUT; k < OUT_STRIDE; ++k) // padding lanes are left as they were
          touched += o[k] != 12345.f;
      }
      else
        for(int k = 0; k < OUT_STRIDE; ++k)
          touched += o[k] != 12345.f;
    }
  expectNear(float(touched), 0.f, "pointwiseHalfTail wrote outside its outputs", 0);
}
#endif

// ---------------------------------------------------------------- first layer + planar features
template <class V>
void testInputLayers(Rng& r)
{
  using namespace eeball::cnn::detail;
  static Buffers b; // zero-initialised pads
  static std::uint8_t patch[3072];
  for(int i = 0; i < 3072; ++i)
    patch[i] = std::uint8_t(r.next(0.f, 256.f));
  fill(Wk, 27, r, -0.01f, 0.01f);  // dw [3][3][3][1]
  alignas(64) float l1dw[3][9] = {};
  for(int tap = 0; tap < 9; ++tap)
    for(int c = 0; c < 3; ++c)
      l1dw[c][tap] = Wk[tap * 3 + c];
  eeball::cnn::kernels::convertInput<V>(patch, b.x);
  for(int rr = 0; rr < 32; ++rr) // the planar, column-parity split layout itself
    for(int col = 0; col < 32; ++col)
      for(int c = 0; c < 3; ++c)
        expectNear(b.x[rr * kXRowStride + c * kXPlane + (col % 2 ? kXPlaneO : kXPlaneE) + col / 2],
                   float(patch[(rr * 32 + col) * 3 + c]), "convertInput", rr * 32 + col, 0.0);
  eeball::cnn::kernels::depthwiseInput<V>(b.x, &l1dw[0][0], b.t1);
  eeball::cnn::ref::toFloat(patch, 3072, A);
  eeball::cnn::ref::depthwise3x3s2(A, 32, 32, 3, 1, Wk, D);
  for(int p = 0; p < 256; ++p)
    for(int c = 0; c < 3; ++c)
      expectNear(b.t1[((p / 16) * 3 + c) * 16 + p % 16], D[p * 3 + c], "convertInput+depthwiseInput", p);
  // pointwise 3 -> 8 into planar features (pre-activation)
  const float alpha = r.next(0.f, 0.5f);
  alignas(64) float w[4][8] = {}, bias[8];
  fill(&w[0][0], 24, r);
  fill(bias, 8, r);
  alignas(64) static float wb[36][8];
  for(int l = 0; l < 8; ++l)
  {
    for(int i = 0; i < 24; ++i)
      wb[i][l] = (&w[0][0])[i];
    for(int o = 0; o < 8; ++o)
      wb[24 + o][l] = bias[o];
  }
  eeball::cnn::kernels::pointwiseInputPlanar<V>(b.t1, &wb[0][0], b.f);
  for(int p = 0; p < 256; ++p)
    for(int c = 0; c < 3; ++c)
      Bf[p * 3 + c] = b.t1[((p / 16) * 3 + c) * 16 + p % 16];
  eeball::cnn::ref::pointwise(Bf, 256, 3, &w[0][0], bias, 8, D);
  for(int y = 0; y < 16; ++y)
    for(int x = 0; x < 16; ++x)
      for(int c = 0; c < 8; ++c)
        expectNear(b.f[featureOffset(V::W, y, x, c)], D[(y * 16 + x) * 8 + c], "pointwiseInputPlanar", y * 16 + x);
  eeball::cnn::ref::leakyRelu(D, 2048, alpha); // D: the features after the activation the kernels defer
  // exit head on the planar features
  fill(Wk, 512, r);
  const float eb = r.next(-1.f, 1.f);
  alignas(64) static float ewp[1024];
  for(int y = 0; y < 8; ++y)
    for(int c = 0; c < 8; ++c)
    {
      if constexpr(V::W == 8)
      {
        for(int xb = 0; xb < 2; ++xb)
          for(int l = 0; l < 4; ++l)
            ewp[((y * 2 + xb) * 4 + c / 2) * 8 + (c % 2) * 4 + l] = Wk[(y * 8 + xb * 4 + l) * 8 + c];
      }
      else
      {
        for(int xb = 0; xb < 4; ++xb)
          for(int l = 0; l < 2; ++l)
            ewp[((y * 4 + xb) * 4 + c / 2) * 4 + (c % 2) * 2 + l] = Wk[(y * 8 + xb * 2 + l) * 8 + c];
      }
    }
  const float logit = eeball::cnn::kernels::exitLogitPlanar<V>(b.f, ewp, alpha, eb);
  eeball::cnn::ref::maxPool2x2(D, 16, 16, 8, C);
  float refLogit;
  eeball::cnn::ref::dense(C, 512, Wk, &eb, 1, &refLogit);
  expectNear(logit, refLogit, "exitLogitPlanar", 0, 1e-4);
  // conv1 on planar features -> NHWC [17][17][4]
  alignas(64) float c1w[8][4], c1b[4];
  fill(&c1w[0][0], 32, r);
  fill(c1b, 4, r);
  for(int i = 0; i < 17 * 17 * 4; ++i)
    b.g[i] = 0.f;
  for(int l = 0; l < 8; ++l)
  {
    for(int i = 0; i < 32; ++i)
      wb[i][l] = (&c1w[0][0])[i];
    for(int k = 0; k < 4; ++k)
      wb[32 + k][l] = c1b[k];
  }
  eeball::cnn::kernels::conv1Planar<V>(b.f, &wb[0][0], alpha, b.g);
  eeball::cnn::ref::pointwise(D, 256, 8, &c1w[0][0], c1b, 4, C);
  eeball::cnn::ref::leakyRelu(C, 1024, alpha);
  for(int y = 0; y < 17; ++y)
    for(int x = 0; x < 17; ++x)
      for(int c = 0; c < 4; ++c)
        expectNear(b.g[(y * 17 + x) * 4 + c], y < 16 && x < 16 ? C[(y * 16 + x) * 4 + c] : 0.f, "conv1Planar",
                   y * 17 + x);
}

template <class V4>
void testDense(Rng& r)
{
  fill(A, 64, r, -2.f, 2.f);
  fill(Wk, 64 * 3, r);
  fill(Bias, 3, r);
  alignas(64) float w[64][4] = {}, b[4] = {Bias[0], Bias[1], Bias[2], 0.f}, out[4];
  for(int i = 0; i < 64; ++i)
    for(int j = 0; j < 3; ++j)
      w[i][j] = Wk[i * 3 + j];
  eeball::cnn::kernels::denseHead<V4>(A, &w[0][0], b, out);
  eeball::cnn::ref::dense(A, 64, Wk, Bias, 3, D);
  for(int j = 0; j < 3; ++j)
    expectNear(out[j], D[j], "denseHead", j);
}

template <class V, class V4>
int run(const char* name, std::uint64_t seed)
{
  Rng r{seed};
  for(int rep = 0; rep < 3; ++rep)
  {
    // the engine's shapes
    testDepthwise<V, 16, 4, 4, 2>(r);
    testDepthwise<V, 8, 8, 8, 4>(r);
    testDepthwise<V, 4, 12, 16, 8>(r);
    // other shapes
    testDepthwise<V, 6, 8, 8, 2>(r);
    testDepthwise<V, 10, 4, 8, 4>(r);
    testDepthwise<V, 12, 12, 12, 2>(r);
    testDepthwise<V, 2, 4, 4, 8>(r);
    testDepthwise<V, 14, 16, 20, 2>(r);
    if constexpr(V::W == 4)
    {
      testDepthwise<V, 8, 4, 4, 1>(r);
      testDepthwise<V, 6, 12, 12, 1>(r);
    }
    // the engine's shapes
    testPointwise<V, 64, 8, 8, 8, 16, 16, 16, 8>(r);
    testPointwise<V, 64, 8, 16, 16, 8, 8, 8, 9>(r);
    testPointwise<V, 16, 4, 32, 32, 20, 24, 24, 4>(r);
    testPointwise<V, 16, 4, 20, 24, 12, 16, 16, 5>(r);
    testPointwise<V, 4, 2, 96, 96, 32, 32, 32, 2>(r);
    testPointwise<V, 4, 2, 32, 32, 16, 16, 16, 2>(r);
    // other shapes (odd channel counts, padded outputs, odd pixel counts)
    testPointwise<V, 12, 4, 5, 8, 7, 8, 8, 5>(r);
    testPointwise<V, 6, 3, 13, 16, 3, 8, 8, 4>(r);
    testPointwise<V, 32, 8, 17, 20, 9, 16, 16, 8>(r);
    testPointwise<V, 9, 3, 40, 40, 24, 24, 24, 3>(r);
    testPointwise<V, 7, 7, 3, 4, 8, 8, 8, 7>(r);
    testPointwise<V4, 20, 5, 8, 8, 4, 4, 4, 6>(r);
#if defined(__AVX2__) && defined(__FMA__)
    if constexpr(V::W == 8)
    {
      testPointwiseHalfTail<16, 4, 32, 32, 2, 24, 24, 4>(r); // the engine's sep3, conv3
      testPointwiseHalfTail<16, 4, 20, 24, 1, 16, 16, 5>(r);
      testPointwiseHalfTail<12, 6, 6, 8, 3, 32, 28, 7>(r); // other shapes
      testPointwiseHalfTail<8, 2, 2, 4, 1, 12, 12, 3>(r);
    }
#endif
    testInputLayers<V>(r);
    testDense<V4>(r);
  }
  std::printf("cnn_kernel_%s: %d checks, %d failed\n", name, checks, fails);
  return fails == 0 ? 0 : 1;
}
} // namespace
} // namespace kt
