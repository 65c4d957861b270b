#pragma once
// Memory layouts shared by the SIMD levels. Plain structs only (this header is included by
// translation units compiled with -mavx2/-march=silvermont: no std:: inline code here).
//
// All activations are channels-last (NHWC), 32-byte aligned, channel counts padded to 4 or 8.
// Tensors read by a stride-2 3x3 depthwise carry one zero row at the bottom and one zero
// column at the right (TF 'same' padding on even sizes pads 0 before, 1 after), so the
// kernels need no bounds checks. Padding lanes/rows are zeroed once and never written.
//
// Depthwise outputs use the engine channel order d = (q*DM + m)*4 + l for input channel
// c = 4q + l and multiplier m (Keras: c*DM + m); the pointwise weight rows are permuted to match.
#include <cstdint>

namespace eeball::cnn::detail
{
// Input as float, planar and split by column parity: 33 rows (row 32 zero) x 3 channel planes x
// [E: 24 (even cols 0,2..30, then zeros: E[16] is the right 'same' padding) | O: 16 (odd cols)].
constexpr int kXPlaneE = 0, kXPlaneO = 24, kXPlane = 40, kXRowStride = 3 * kXPlane;
constexpr int kXSize = 33 * kXRowStride;
constexpr int kFeatureFloats = 16 * 16 * 8; // stage-1 features of one patch (either layout)

struct alignas(64) Buffers
{
  alignas(32) float x[kXSize]; // input as float, planar, column-parity split (see above)
  alignas(32) float t1[16 * 3 * 16]; // sep1 depthwise out, planar [y][c][x]
  alignas(32) float f[16 * 16 * 8]; // FEATURES (SIMD levels): sep1 out BEFORE its LeakyReLU (applied by the
                                    // consumers), planar blocks, see featureOffset()
  alignas(32) float fRef[16 * 16 * 8]; // FEATURES (scalar level): NHWC [16][16][8]
  alignas(32) float g[17 * 17 * 4]; // conv1 out, [17][17][4] zero row/col 16
  alignas(32) float t2[8 * 8 * 8]; // sep2 depthwise out
  alignas(32) float h[8 * 8 * 16]; // sep2 out
  alignas(32) float c3[9 * 9 * 8]; // conv2 out, [9][9][8] zero row/col 8
  alignas(32) float t3[4 * 4 * 32]; // sep3 depthwise out
  alignas(32) float m[4 * 4 * 24]; // sep3 out (20 used)
  alignas(32) float c4[5 * 5 * 16]; // conv3 out, [5][5][16] (12 used) zero row/col 4
  alignas(32) float t4[2 * 2 * 96]; // sep4 depthwise out
  alignas(32) float n[2 * 2 * 32]; // sep4 out
  alignas(32) float p[2 * 2 * 16]; // conv4 out = flatten(64)
  alignas(32) float pooled[8 * 8 * 8]; // exit max pool
  alignas(32) float out[8];
};

struct alignas(64) Packed
{
  float alpha;
  float exitBias;
  alignas(32) float l1dw[3][9]; // sep1 depthwise (input scale folded in): channel x tap (dy*3+dx)
  alignas(32) float l1pwB[32][8]; // sep1 pointwise 3->8 and bias, pre-broadcast for the pixel-vectorised kernel
  alignas(32) float c1wB[36][8];  // conv1 8->4 and bias, pre-broadcast
  alignas(32) float s2dw[9][8];
  alignas(32) float s2pw[8][16];
  alignas(32) float s2b[16];
  alignas(32) float c2w[16][8];
  alignas(32) float c2b[8];
  alignas(32) float s3dw[9][32];
  alignas(32) float s3pw[32][24];
  alignas(32) float s3b[24];
  alignas(32) float s3pwT[16][8]; // sep3 outputs 16..19 by input-channel pair, for pointwiseHalfTail (AVX2)
  alignas(32) float s3bT[8];
  alignas(32) float c3w[20][16];
  alignas(32) float c3b[16];
  alignas(32) float c3wT[10][8]; // conv3 outputs 8..11 alike
  alignas(32) float c3bT[8];
  alignas(32) float s4dw[9][96];
  alignas(32) float s4pw[96][32];
  alignas(32) float s4b[32];
  alignas(32) float c4w[32][16];
  alignas(32) float c4b[16];
  alignas(32) float dw[64][4];
  alignas(32) float db[4];
  alignas(32) float ew8[8 * 2 * 4 * 8]; // exit dense for the planar features, W = 8: [y'][xb][c/2][c%2][4]
  alignas(32) float ew4[8 * 4 * 4 * 4]; // the same for W = 4: [y'][xb][c/2][c%2][2]
};

// Stage-1 features of the SIMD levels (vector width W = 4 or 8): blocks of W pixels of one row,
// [y 16][xb 16/W][c 8][lane W]. Lane l of a block holds column xb*W + laneToX(W, l):
// W = 4: natural order; W = 8: 0 2 4 6 1 3 5 7 (what an in-lane 4x4 transpose of pixel pairs gives).
constexpr int laneToX(int w, int lane) { return w == 8 ? (lane < 4 ? 2 * lane : 2 * (lane - 4) + 1) : lane; }
constexpr int featureOffset(int w, int y, int x, int c)
{
  int lane = 0;
  for(int l = 0; l < w; ++l)
    if(laneToX(w, l) == x % w)
      lane = l;
  return ((y * (16 / w) + x / w) * 8 + c) * w + lane;
}
} // namespace eeball::cnn::detail
