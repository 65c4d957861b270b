#pragma once
// One row or column of an Image, pixel by pixel as (Y, U, V), in each of its two layouts: the scan
// loops (scan lines, candidate extents, field colour samples) are compiled once per layout, so
// the layout is chosen once per frame, not per pixel, and neither layout is converted.
//  - YUYV: pixel x of a row at byte 2x (Y), its pair's U, V at 4 (x / 2) + 1, + 3;
//  - NV12: Y at x of the Y row, U, V of its 2 x 2 block at 2 (x / 2), + 1 of UV row y / 2.
#include <cstddef>
#include <cstdint>

#include "eeball/representations/Image.h"

namespace eeball::image_lines
{
/// Pixels of one YUYV image line: ALONG_ROW = true: row y, indexed by x; false: column x, indexed by y.
template<bool ALONG_ROW> struct Yuyv
{
  const uint8_t* luma;    ///< Y of index 0
  const uint8_t* chroma;  ///< U of index 0 (V two bytes on)
  std::size_t rowStep;
  Yuyv(const Image& image, int x, int y)
      : luma(ALONG_ROW ? image.yuyv.ptr<uint8_t>(y) : image.yuyv.data + 2 * x),
        chroma(ALONG_ROW ? image.yuyv.ptr<uint8_t>(y) + 1 : image.yuyv.data + 4 * (x / 2) + 1),
        rowStep(image.yuyv.step[0])
  {
  }
  template<class F> auto at(int p, F&& f) const
  {
    if constexpr(ALONG_ROW)
    {
      const uint8_t* c = chroma + 4 * (p >> 1);
      return f(luma[2 * p], c[0], c[2]);
    }
    else
    {
      const std::size_t off = static_cast<std::size_t>(p) * rowStep;
      return f(luma[off], chroma[off], chroma[off + 2]);
    }
  }
};

/// Pixels of one NV12 image line (as Yuyv): Y from the Y plane, U V from the block's pair.
template<bool ALONG_ROW> struct Nv12
{
  const uint8_t* luma;    ///< Y of index 0
  const uint8_t* chroma;  ///< U of index 0 (V one byte on)
  std::size_t lumaStep, chromaStep;
  Nv12(const Image& image, int x, int y)
      : luma(ALONG_ROW ? image.nv12Y.ptr<uint8_t>(y) : image.nv12Y.data + x),
        chroma(ALONG_ROW ? image.nv12UV.ptr<uint8_t>(y / 2) : image.nv12UV.data + 2 * (x / 2)),
        lumaStep(image.nv12Y.step[0]),
        chromaStep(image.nv12UV.step[0])
  {
  }
  template<class F> auto at(int p, F&& f) const
  {
    if constexpr(ALONG_ROW)
    {
      const uint8_t* c = chroma + 2 * (p >> 1);
      return f(luma[p], c[0], c[1]);
    }
    else
    {
      const uint8_t* c = chroma + static_cast<std::size_t>(p >> 1) * chromaStep;
      return f(luma[static_cast<std::size_t>(p) * lumaStep], c[0], c[1]);
    }
  }
};

/// Calls f with a tag type whose template Line<ALONG_ROW> is the image's layout (Yuyv or Nv12).
struct YuyvLayout
{
  template<bool ALONG_ROW> using Line = Yuyv<ALONG_ROW>;
};
struct Nv12Layout
{
  template<bool ALONG_ROW> using Line = Nv12<ALONG_ROW>;
};
template<class F> auto withLayout(const Image& image, F&& f)
{
  return image.isNv12() ? f(Nv12Layout{}) : f(YuyvLayout{});
}
}  // namespace eeball::image_lines
