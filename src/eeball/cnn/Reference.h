#pragma once
// Plain scalar reference: generic NHWC kernels with TensorFlow semantics, the folded weights
// in Keras order, and the reference network. Every SIMD kernel is tested against these.
#include <cstdint>
#include <vector>

namespace eeball::cnn
{
/// Weights after folding BatchNorm (and the 1/255 input scale into sep1's depthwise), Keras order.
/// dw: [3][3][C][dm] (output channel c*dm+m), pw/kernel: [Cin][Cout], dense: [in][out].
struct FoldedWeights
{
  float alpha = 0.1f;
  float exitThreshold = 0.5f;
  float acceptThreshold = 0.5f;
  std::vector<float> s1dw, s1pw, s1b;   // [3][3][3][1], [3][8], [8]
  std::vector<float> c1w, c1b;          // [8][4], [4]
  std::vector<float> s2dw, s2pw, s2b;   // [3][3][4][2], [8][16], [16]
  std::vector<float> c2w, c2b;          // [16][8], [8]
  std::vector<float> s3dw, s3pw, s3b;   // [3][3][8][4], [32][20], [20]
  std::vector<float> c3w, c3b;          // [20][12], [12]
  std::vector<float> s4dw, s4pw, s4b;   // [3][3][12][8], [96][32], [32]
  std::vector<float> c4w, c4b;          // [32][16], [16]
  std::vector<float> dw, db;            // [64][3], [3]
  std::vector<float> ew;                // [512] (exit dense, Keras flatten order y,x,c)
  float eb = 0.f;
};

namespace ref
{
/// TF 'same' padding: number of padded rows/cols before the data.
int samePadBefore(int in, int kernel, int stride);
/// Depthwise 3x3, stride 2, 'same'. in [H][W][C], w [3][3][C][dm], out [Ho][Wo][C*dm].
void depthwise3x3s2(const float* in, int h, int w, int c, int dm, const float* weights, float* out);
/// 1x1 convolution with bias: in [n][cin], w [cin][cout], out [n][cout].
void pointwise(const float* in, int n, int cin, const float* w, const float* bias, int cout, float* out);
void leakyRelu(float* x, int n, float alpha);
/// 2x2 max pooling stride 2 ('valid'), in [H][W][C] -> [H/2][W/2][C].
void maxPool2x2(const float* in, int h, int w, int c, float* out);
/// Dense: out[j] = b[j] + sum_i in[i] w[i][j].
void dense(const float* in, int n, const float* w, const float* bias, int m, float* out);
float sigmoid(float x);
/// uint8 -> float (no scaling: the scale is folded into the first weights).
void toFloat(const std::uint8_t* in, int n, float* out);

/// Reference network. Features: NHWC [16][16][8]. out3: {confidence, x, y}.
float stage1(const FoldedWeights& w, const std::uint8_t* patch, float* features);
void stage2(const FoldedWeights& w, const float* features, float* out3);
/// Full CNN (no exit head); the features (NHWC) are left in `features`.
void full(const FoldedWeights& w, const std::uint8_t* patch, float* features, float* out3);
} // namespace ref
} // namespace eeball::cnn
