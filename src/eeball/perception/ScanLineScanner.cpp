#include "eeball/perception/ScanLineScanner.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "eeball/perception/ImageLines.h"

namespace eeball
{
namespace
{
/// v rounded toward zero into [lo, hi]; NaN gives lo. Horizon rows and expected radii come from
/// the camera pose and can be inf or NaN for extreme (fuzzed) matrices: casting those is UB.
int clampedInt(double v, int lo, int hi)
{
  if(!(v > lo))
    return lo;
  return v >= hi ? hi : static_cast<int>(v);
}
}  // namespace

void ScanLineScanner::scan(const Image& image, const geometry::CameraModel& camera, const FieldColor& color,
                           ScanLines& out) const
{
  out.lines.clear();
  out.segments.clear();
  out.valid = false;
  const int spacing = std::max(2, params.spacing & ~1);
  out.spacing = spacing;
  if(!image.valid || !image.hasPixels() || !camera.valid)
    return;
  const int w = image.width(), h = image.height();
  if(camera.width != w || camera.height != h)
    return;
  const int columns = w / spacing;
  const int maxLevel = std::max(0, params.maxLevel);

  // the column loop once per image layout (YUYV, NV12): the layout's addressing is compiled in
  image_lines::withLayout(image, [&](auto layout) {
    using Column = typename decltype(layout)::template Line<false>;
    for(int i = 0; i < columns; ++i)
    {
      // the first and the last column run fully, so balls cut by the left or right border are seen
      int level = maxLevel;
      if(i != 0 && i != columns - 1)
        level = std::min(maxLevel, __builtin_ctz(static_cast<unsigned>(i)));
      const int x = i * spacing + spacing / 2;
      const double u = x + 0.5;
      const int yTop = clampedInt(std::ceil(camera.firstRowBelowHorizon(u)), 0, h);
      if(yTop >= h)
        continue;
      // radius threshold beyond which the next coarser column set is dense enough
      const float coarser = static_cast<float>(spacing << (level + 1));
      const float rStop = level < maxLevel ? coarser / params.spacingPerRadius : 1e9f;

      ScanLines::Line line;
      line.x = static_cast<int16_t>(x);
      line.yTop = static_cast<int16_t>(yTop);
      line.level = static_cast<uint8_t>(level);
      line.firstSegment = static_cast<uint32_t>(out.segments.size());

      const Column column(image, x, 0);
      int y = yTop;
      int yStep = 1;
      int nextCheck = y;  // row at which the expected radius is looked at again
      int yEnd = h;
      uint8_t current = 255;
      int segStart = y;
      // The radius at the next check row is computed as soon as that row is known (the step does
      // not change in between): its divisions and square root then run alongside the samples up
      // to it instead of stalling the walk there. Same rows, same values as computing it there.
      const geometry::ColumnRadius radiusAt(camera, u, params.ballRadius);
      std::optional<double> nextRadius = radiusAt.at(y + 0.5);
      while(y < yEnd)
      {
        if(y >= nextCheck)
        {
          const float rr = nextRadius ? static_cast<float>(*nextRadius) : 0.f;
          if(rr >= rStop && yEnd == h)
            yEnd = clampedInt(y + std::ceil(rStop) + 1.0, y + 1, h);  // finish the ball just crossing
          yStep = clampedInt(params.yStepPerRadius * rr, 1, std::max(1, params.maxYStep));
          nextCheck = y + 16;
          // the first sample row at or after nextCheck
          const int checkRow = y + (16 + yStep - 1) / yStep * yStep;
          if(checkRow < yEnd)
            nextRadius = radiusAt.at(checkRow + 0.5);
        }
        const uint8_t c = column.at(y, [&](int Y, int U, int V) { return static_cast<uint8_t>(color.classify(Y, U, V)); });
        if(c != current)
        {
          if(current != 255)
            out.segments.push_back({static_cast<int16_t>(segStart), static_cast<int16_t>(y), static_cast<ColorClass>(current)});
          current = c;
          segStart = y;
        }
        y += yStep;
      }
      const int stop = std::min(y, yEnd);
      if(current != 255)
        out.segments.push_back({static_cast<int16_t>(segStart), static_cast<int16_t>(stop), static_cast<ColorClass>(current)});
      line.yBottom = static_cast<int16_t>(stop);
      line.segmentCount = static_cast<uint32_t>(out.segments.size()) - line.firstSegment;
      out.lines.push_back(line);
    }
  });
  out.valid = !out.lines.empty();
}
}  // namespace eeball
