#pragma once
// The hand-written parts of PatchExtractor::extractBox, one set per instruction set, chosen at run
// time: "scalar" (the reference every other set is checked against, frame_bench --check-patches),
// "ssse3" (every x86-64 machine of the last 15 years and the NAO's Atom), "avx2" (where the
// build has the AVX2 level) and "neon" (AArch64 builds, PatchKernelsNeon.cpp). Each set reproduces OpenCV's integer arithmetic bit for bit.
// The row samplers read one of the two image layouts (Image.h): YUYV (one packed row) or NV12
// (a Y row and the UV row of its 2 x 2 blocks); the resampling and conversion rows after them
// work on planar int16 Y, Cr, Cb and serve both.
#include <array>
#include <cstdint>
#include <vector>

#include "eeball/perception/PatchExtractor.h"

namespace eeball::patch_kernels
{
/// The samples of a box whose columns are not consecutive pixels (cell between 1 and 2 px), in
/// groups of 8: every sample of a group lies in the 48 bytes from the group's first pixel pair,
/// and its Y, V and U are picked (and widened to int16) by byte shuffles with masks made once per
/// box. Groups that would read past the row or hold a sample outside the image: ok = false.
/// (No initialisers: extractBox keeps 16 of them on the stack for every patch; planGroups sets
/// what is read.)
struct SampleGroup
{
  int first;   ///< byte offset of the group's first pixel pair in the row
  bool ok;
  std::array<std::array<std::array<uint8_t, 16>, 3>, 3> mask;  ///< [plane Y, V, U][16-byte block]
};

/// The groups of a box's n sampled columns (n a multiple of 8, else none: returns 0), from each
/// column's byte offsets of its Y and of its pixel pair in a row (-1 outside the image).
int planGroups(const int* yOfs, const int* pairOfs, int n, int rowBytes, SampleGroup* groups);

/// NV12's SampleGroup: 8 samples of cell 1..2 px span at most 15 pixels, so their Y lie in the 16
/// bytes of the Y row from the first sample and their U V in the 16 bytes of the UV row from the
/// first sample's pair; one load per row, one byte shuffle per plane (masks made once per box).
struct SampleGroupNv12
{
  int yFirst;   ///< byte offset of the group's first sample in the Y row
  int uvFirst;  ///< byte offset of its U V pair in the UV row
  bool ok;
  std::array<std::array<uint8_t, 16>, 3> mask;  ///< [plane Y (from the Y row), V, U (from the UV row)]
};

/// planGroups for NV12: yOfs[i] the byte offset of column i in the Y row, pairOfs[i] that of its
/// U V pair in the UV row (-1 outside the image); both rows hold width bytes.
int planGroupsNv12(const int* yOfs, const int* pairOfs, int n, int width, SampleGroupNv12* groups);

/// One sampled row of a box whose samples are pixels x0 .. x0 + n - 1 (all inside the image):
/// planar Y, Cr (= V), Cb (= U); Y at stride 2, each pixel pair's U and V for both its pixels.
using SampleContiguous = void (*)(const uint8_t* row, int rowBytes, int x0, int n, int16_t* y, int16_t* cr,
                                  int16_t* cb);
/// One sampled row of a box with cell 1..2 px, the groups whose ok is set (the rest: the caller).
using SampleGroups = void (*)(const uint8_t* row, const SampleGroup* groups, int count, int16_t* y, int16_t* cr,
                              int16_t* cb);
/// SampleContiguous for NV12: yRow (width bytes) and uvRow (the U V pairs of its blocks, width bytes).
using SampleContiguousNv12 = void (*)(const uint8_t* yRow, const uint8_t* uvRow, int width, int x0, int n, int16_t* y,
                                      int16_t* cr, int16_t* cb);
/// SampleGroups for NV12.
using SampleGroupsNv12 = void (*)(const uint8_t* yRow, const uint8_t* uvRow, const SampleGroupNv12* groups, int count,
                                  int16_t* y, int16_t* cr, int16_t* cb);
/// The enlarging path's horizontal pass for one plane of one sampled row (cv::resize INTER_LINEAR):
/// hor[dx] = (line[ofs0[dx]] * a0[dx] + line[ofs1[dx]] * a1[dx]) >> 4, dx 0..31, line holding
/// n < 32 samples (0..255; 32 readable).
using HorizontalPass = void (*)(const int16_t* line, const PatchExtractor::LinearTable& t, int16_t* hor);
/// 32 pixels of planar Y, Cr, Cb to interleaved RGB (cv::cvtColor(COLOR_YCrCb2RGB)).
using ConvertRow = void (*)(const int16_t* y, const int16_t* cr, const int16_t* cb, uint8_t* out);

struct KernelSet
{
  const char* name;
  SampleContiguous sampleContiguous;
  SampleGroups sampleGroups;  ///< none: the caller's scalar loop
  HorizontalPass horizontalPass;
  ConvertRow convertRow;
  SampleContiguousNv12 sampleContiguousNv12;
  SampleGroupsNv12 sampleGroupsNv12;  ///< none: the caller's scalar loop
};

/// The NEON set (PatchKernelsNeon.cpp, AArch64 builds only).
KernelSet neonKernelSet();

/// The sets this machine runs, "scalar" first, the best last.
const std::vector<KernelSet>& available();
/// The set extractBox uses (process-wide; the best by default).
const KernelSet& current();
/// Makes the named set current; false when it is not available.
bool select(const char* name);
}  // namespace eeball::patch_kernels
