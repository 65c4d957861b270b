#pragma once
// Vertical scan lines over the part of the image below the horizon, run-length
// encoded into colour-classified segments. Column density adapts to the
// expected ball size: the finest columns (every minColumnSpacing px) only reach
// as far down as a ball would still be missed by the coarser ones.
#include <cstdint>
#include <vector>

#include "eeball/representations/FieldColor.h"

struct ScanLines
{
  struct Segment
  {
    int16_t yStart = 0;   ///< first row (inclusive)
    int16_t yEnd = 0;     ///< last row (exclusive)
    ColorClass color = ColorClass::other;
  };
  struct Line
  {
    int16_t x = 0;            ///< image column
    int16_t yTop = 0;         ///< first scanned row (horizon or image top)
    int16_t yBottom = 0;      ///< scanning stopped here (exclusive)
    uint8_t level = 0;        ///< 0 = finest column; level k columns are 2^k * spacing apart
    uint32_t firstSegment = 0;
    uint32_t segmentCount = 0;
  };

  bool valid = false;          ///< false: no usable pose / no ground in view
  int spacing = 4;             ///< px between level-0 columns
  std::vector<Line> lines;     ///< left to right
  std::vector<Segment> segments;
};
