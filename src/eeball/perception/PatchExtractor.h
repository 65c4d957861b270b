#pragma once
// A square box around each candidate (side = 2 * patchScale * radius, integer
// aligned), resampled to 32x32 in YUV (sampled at 32 m x 32 m cell centres and
// averaged m x m, m = 1..4, when shrinking; bilinear when enlarging) and
// converted to RGB (full-range BT.601 YCbCr, as image/YuyvConversion). Parts outside the
// image are filled with a neutral value. The patch keeps the exact box it was cut from, so
// patch coordinates map back: image = origin + patch * size / 32.
//
// extractBox samples the YUYV or NV12 image directly into the patch with integer arithmetic that
// reproduces OpenCV's cv::resize (INTER_AREA at integer factors, INTER_LINEAR's fixed-point
// weights) and cv::cvtColor(COLOR_YCrCb2RGB) bit for bit; extractBoxReference is the former
// implementation (a box buffer plus those two OpenCV calls), kept as the parity checks' reference.
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/Image.h"

namespace eeball
{
struct PatchParams
{
  float patchScale = 1.5f;   ///< box side = 2 * patchScale * candidate radius
  int minBoxSize = 6;        ///< px
  int fillValue = 128;       ///< R = G = B of pixels outside the image

  template<class V> void visit(V&& v)
  {
    v("patchScale", patchScale, 0.5f, 5.f);
    v("minBoxSize", minBoxSize, 2, 1000);
    v("fillValue", fillValue, 0, 255);
  }
};

class PatchExtractor
{
public:
  PatchParams params;
  /// Every candidate's box and pixels (out.cutPixels cleared).
  void extract(const Image& image, const BallCandidates& candidates, BallPatches& out);
  /// The boxes alone: side = round(2 * patchScale * radius) (>= minBoxSize), origin = round(centre - side / 2).
  void boxes(const BallCandidates& candidates, BallPatches& out) const;
  /// The pixels of one patch whose box is set (boxes()).
  void cut(const Image& image, BallPatch& patch);
  /// One patch for a box (origin x0, y0, side s in px), also used by tests.
  void extractBox(const Image& image, int x0, int y0, int s, BallPatch& patch);
  /// The former implementation (box buffer, cv::resize, cv::cvtColor): the same bytes, slower.
  void extractBoxReference(const Image& image, int x0, int y0, int s, BallPatch& patch);

  /// The kernel sets of extractBox (PatchKernels.h: row sampling, the enlarging path's horizontal
  /// pass, the YCrCb -> RGB rows) this machine runs: "scalar" first, then "ssse3", "avx2" where
  /// supported and built; and the one extractBox uses (process-wide, the best by default). For the
  /// parity check, which compares every set with the reference path.
  static std::vector<const char*> kernelSets();
  static bool setKernelSet(const char* name);
  static const char* kernelSet();

  /// OpenCV's INTER_LINEAR fixed-point tables for enlarging n (< 32) samples to 32 (public for
  /// the horizontal-pass kernels).
  struct LinearTable
  {
    bool ready = false;
    std::array<int16_t, 32> ofs0{}, ofs1{};  ///< sample indices (clamped to 0..n-1)
    alignas(32) std::array<int16_t, 32> a0{}, a1{};  ///< horizontal weights (sum 2048)
    std::array<int16_t, 32> b0{}, b1{};      ///< vertical weights (of the unclamped position)
    std::array<int16_t, 32> row0{}, row1{};  ///< sample rows (clipped to 0..n-1)
    /// ofs0 / ofs1 as byte-shuffle indices into a row's first and second 16 samples (0x80 where
    /// the sample lies in the other half: pshufb gives 0 there)
    alignas(32) std::array<uint8_t, 32> lo0{}, hi0{}, lo1{}, hi1{};
  };

private:
  const LinearTable& linearTable(int n);

  std::vector<uint8_t> boxBuffer;  ///< reused buffers
  cv::Mat yuv32;
  std::vector<int> xs;
  std::array<LinearTable, 32> linear_;
};
}  // namespace eeball
