#include "eeball/cnn/Reference.h"

#include <algorithm>
#include <cmath>

namespace eeball::cnn::ref
{
int samePadBefore(int in, int kernel, int stride)
{
  const int out = (in + stride - 1) / stride;
  const int total = std::max((out - 1) * stride + kernel - in, 0);
  return total / 2;
}

void depthwise3x3s2(const float* in, int h, int w, int c, int dm, const float* weights, float* out)
{
  const int ho = (h + 1) / 2, wo = (w + 1) / 2;
  const int pt = samePadBefore(h, 3, 2), pl = samePadBefore(w, 3, 2);
  for(int y = 0; y < ho; ++y)
    for(int x = 0; x < wo; ++x)
      for(int ci = 0; ci < c; ++ci)
        for(int m = 0; m < dm; ++m)
        {
          double acc = 0.0;
          for(int dy = 0; dy < 3; ++dy)
            for(int dx = 0; dx < 3; ++dx)
            {
              const int iy = y * 2 + dy - pt, ix = x * 2 + dx - pl;
              if(iy < 0 || iy >= h || ix < 0 || ix >= w)
                continue;
              acc += double(in[(iy * w + ix) * c + ci]) * weights[((dy * 3 + dx) * c + ci) * dm + m];
            }
          out[(y * wo + x) * c * dm + ci * dm + m] = float(acc);
        }
}

void pointwise(const float* in, int n, int cin, const float* w, const float* bias, int cout, float* out)
{
  for(int p = 0; p < n; ++p)
    for(int o = 0; o < cout; ++o)
    {
      double acc = bias ? bias[o] : 0.0;
      for(int i = 0; i < cin; ++i)
        acc += double(in[p * cin + i]) * w[i * cout + o];
      out[p * cout + o] = float(acc);
    }
}

void leakyRelu(float* x, int n, float alpha)
{
  for(int i = 0; i < n; ++i)
    x[i] = x[i] < 0.f ? x[i] * alpha : x[i];
}

void maxPool2x2(const float* in, int h, int w, int c, float* out)
{
  for(int y = 0; y < h / 2; ++y)
    for(int x = 0; x < w / 2; ++x)
      for(int k = 0; k < c; ++k)
      {
        float m = in[((2 * y) * w + 2 * x) * c + k];
        m = std::max(m, in[((2 * y) * w + 2 * x + 1) * c + k]);
        m = std::max(m, in[((2 * y + 1) * w + 2 * x) * c + k]);
        m = std::max(m, in[((2 * y + 1) * w + 2 * x + 1) * c + k]);
        out[(y * (w / 2) + x) * c + k] = m;
      }
}

void dense(const float* in, int n, const float* w, const float* bias, int m, float* out)
{
  pointwise(in, 1, n, w, bias, m, out);
}

float sigmoid(float x) { return 1.f / (1.f + std::exp(-x)); }

void toFloat(const std::uint8_t* in, int n, float* out)
{
  for(int i = 0; i < n; ++i)
    out[i] = float(in[i]);
}

namespace
{
// sepconv (dw + pw + folded BN bias) + leaky; returns output size
void sepBlock(const float* in, int h, int c, int dm, const std::vector<float>& dw, const std::vector<float>& pw,
              const std::vector<float>& b, float alpha, float* tmp, float* out)
{
  depthwise3x3s2(in, h, h, c, dm, dw.data(), tmp);
  const int n = (h / 2) * (h / 2);
  const int cout = int(b.size());
  pointwise(tmp, n, c * dm, pw.data(), b.data(), cout, out);
  leakyRelu(out, n * cout, alpha);
}
void convBlock(const float* in, int n, const std::vector<float>& w, const std::vector<float>& b, float alpha,
               float* out)
{
  const int cout = int(b.size());
  const int cin = int(w.size()) / cout;
  pointwise(in, n, cin, w.data(), b.data(), cout, out);
  leakyRelu(out, n * cout, alpha);
}
} // namespace

float stage1(const FoldedWeights& w, const std::uint8_t* patch, float* features)
{
  float x[32 * 32 * 3], tmp[16 * 16 * 3], pooled[512];
  toFloat(patch, 32 * 32 * 3, x);
  sepBlock(x, 32, 3, 1, w.s1dw, w.s1pw, w.s1b, w.alpha, tmp, features);
  maxPool2x2(features, 16, 16, 8, pooled);
  float logit;
  dense(pooled, 512, w.ew.data(), &w.eb, 1, &logit);
  return sigmoid(logit);
}

void stage2(const FoldedWeights& w, const float* features, float* out3)
{
  float a[16 * 16 * 4], t[8 * 8 * 8], b[8 * 8 * 16], c[8 * 8 * 8], t3[4 * 4 * 32], d[4 * 4 * 20], e[4 * 4 * 12],
      t4[2 * 2 * 96], f[2 * 2 * 32], g[2 * 2 * 16];
  convBlock(features, 256, w.c1w, w.c1b, w.alpha, a);
  sepBlock(a, 16, 4, 2, w.s2dw, w.s2pw, w.s2b, w.alpha, t, b);
  convBlock(b, 64, w.c2w, w.c2b, w.alpha, c);
  sepBlock(c, 8, 8, 4, w.s3dw, w.s3pw, w.s3b, w.alpha, t3, d);
  convBlock(d, 16, w.c3w, w.c3b, w.alpha, e);
  sepBlock(e, 4, 12, 8, w.s4dw, w.s4pw, w.s4b, w.alpha, t4, f);
  convBlock(f, 4, w.c4w, w.c4b, w.alpha, g);
  dense(g, 64, w.dw.data(), w.db.data(), 3, out3);
  out3[0] = sigmoid(out3[0]);
}

void full(const FoldedWeights& w, const std::uint8_t* patch, float* features, float* out3)
{
  float x[32 * 32 * 3], tmp[16 * 16 * 3];
  toFloat(patch, 32 * 32 * 3, x);
  sepBlock(x, 32, 3, 1, w.s1dw, w.s1pw, w.s1b, w.alpha, tmp, features);
  stage2(w, features, out3);
}
} // namespace eeball::cnn::ref
