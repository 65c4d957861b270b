#include "eeball/perception/ScanLineScanner.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

namespace eeball
{
namespace
{
/// samples between two looks at the expected radius: 16 rows at step 1
constexpr int kChunk = 16;

/// v rounded toward zero into [lo, hi]; NaN gives lo. Horizon rows and expected radii come from
/// the camera pose and can be inf or NaN for extreme (fuzzed) matrices: casting those is UB.
int clampedInt(double v, int lo, int hi)
{
  if(!(v > lo))
    return lo;
  return v >= hi ? hi : static_cast<int>(v);
}

/// One scan line to walk: its column, where it starts and the radius beyond which it stops.
struct Column
{
  int x = 0;          ///< image column; the sample at row y is the 32-bit word at base + y * rowStep + 2 * x:
  double u = 0;       ///< Y of pixel x (x is even), U, Y of pixel x + 1, V
  int yTop = 0;
  float rStop = 0;    ///< the next coarser column set is dense enough from this expected radius on
  const uint8_t* col = nullptr;
  std::size_t rowStep = 0;
};

/// The columns of the scan lines and their bookkeeping; walk(column, emit) appends the column's
/// segments through emit(yStart, yEnd, class) and returns the row where it stopped.
template<class Walk>
void scanColumns(const ScanLineParams& params, const Image& image, const geometry::CameraModel& camera, ScanLines& out,
                 Walk&& walk)
{
  out.lines.clear();
  out.segments.clear();
  out.valid = false;
  const int spacing = std::max(2, params.spacing & ~1);
  out.spacing = spacing;
  if(!image.valid || image.yuyv.empty() || image.yuyv.type() != CV_8UC2 || !camera.valid)
    return;
  const int w = image.width(), h = image.height();
  if(camera.width != w || camera.height != h)
    return;
  const int columns = w / spacing;
  const int maxLevel = std::max(0, params.maxLevel);
  auto emit = [&out](int yStart, int yEnd, uint8_t c) {
    out.segments.push_back({static_cast<int16_t>(yStart), static_cast<int16_t>(yEnd), static_cast<ColorClass>(c)});
  };
  for(int i = 0; i < columns; ++i)
  {
    // the first and the last column run fully, so balls cut by the left or right border are seen
    int level = maxLevel;
    if(i != 0 && i != columns - 1)
      level = std::min(maxLevel, __builtin_ctz(static_cast<unsigned>(i)));
    Column c;
    c.x = i * spacing + spacing / 2;
    c.u = c.x + 0.5;
    c.yTop = clampedInt(std::ceil(camera.firstRowBelowHorizon(c.u)), 0, h);
    if(c.yTop >= h)
      continue;
    c.rStop = level < maxLevel ? static_cast<float>(spacing << (level + 1)) / params.spacingPerRadius : 1e9f;
    c.col = image.yuyv.data + 2 * c.x;
    c.rowStep = image.yuyv.step[0];

    ScanLines::Line line;
    line.x = static_cast<int16_t>(c.x);
    line.yTop = static_cast<int16_t>(c.yTop);
    line.level = static_cast<uint8_t>(level);
    line.firstSegment = static_cast<uint32_t>(out.segments.size());
    line.yBottom = static_cast<int16_t>(walk(c, emit));
    line.segmentCount = static_cast<uint32_t>(out.segments.size()) - line.firstSegment;
    out.lines.push_back(line);
  }
  out.valid = !out.lines.empty();
}

/// At a look at the expected radius rr in row y: the end of the line (once it is known) and the step.
int stepAt(const ScanLineParams& params, const Column& c, float rr, int y, int h, int& yEnd)
{
  if(rr >= c.rStop && yEnd == h)
    yEnd = clampedInt(y + std::ceil(c.rStop) + 1.0, y + 1, h);  // finish the ball just crossing
  return clampedInt(params.yStepPerRadius * rr, 1, std::max(1, params.maxYStep));
}
}  // namespace

void ScanLineScanner::scan(const Image& image, const geometry::CameraModel& camera, const FieldColor& color,
                           ScanLines& out) const
{
  const int h = image.height();
  scanColumns(params, image, camera, out, [&](const Column& c, auto&& emit) {
    int y = c.yTop, yEnd = h, segStart = y;
    uint8_t current = 255;
    // The radius at the next check row is computed as soon as that row is known (the step does
    // not change in between): its divisions and square root then run alongside the samples up
    // to it instead of stalling the walk there. Same rows, same values as computing it there.
    const geometry::ColumnRadius radiusAt(camera, c.u, params.ballRadius);
    std::optional<double> nextRadius = radiusAt.at(y + 0.5);
    while(y < yEnd)
    {
      // y is a check row
      const int yStep = stepAt(params, c, nextRadius ? static_cast<float>(*nextRadius) : 0.f, y, h, yEnd);
      // the rows up to the next check row (16 rows on), sampled at this step: their loads first, all
      // independent (the frame is read by columns, so each may wait on memory), then classified in one
      // loop that vectorises, then run-length encoded
      const int count = std::min((kChunk + yStep - 1) / yStep, (yEnd - y + yStep - 1) / yStep);
      const int checkRow = y + count * yStep;  // the first sample row at or after y + 16, or past yEnd
      if(checkRow < yEnd)
        nextRadius = radiusAt.at(checkRow + 0.5);
      uint32_t words[kChunk];
      for(int k = 0; k < kChunk; ++k)
        std::memcpy(&words[k], c.col + static_cast<std::size_t>(y + std::min(k, count - 1) * yStep) * c.rowStep, 4);
      uint8_t classes[kChunk];
      for(int k = 0; k < kChunk; ++k)
        classes[k] = static_cast<uint8_t>(color.classify(static_cast<int>(words[k] & 0xff),
                                                         static_cast<int>((words[k] >> 8) & 0xff),
                                                         static_cast<int>(words[k] >> 24)));
      for(int k = 0; k < count; ++k)
        if(classes[k] != current)
        {
          const int row = y + k * yStep;
          if(current != 255)
            emit(segStart, row, current);
          current = classes[k];
          segStart = row;
        }
      y = checkRow;
    }
    const int stop = std::min(y, yEnd);
    if(current != 255)
      emit(segStart, stop, current);
    return stop;
  });
}

void ScanLineScanner::scanSampleBySample(const Image& image, const geometry::CameraModel& camera,
                                         const FieldColor& color, ScanLines& out) const
{
  const int h = image.height();
  scanColumns(params, image, camera, out, [&](const Column& c, auto&& emit) {
    int y = c.yTop, yStep = 1, nextCheck = y, yEnd = h, segStart = y;
    uint8_t current = 255;
    while(y < yEnd)
    {
      if(y >= nextCheck)
      {
        const std::optional<double> r = camera.expectedBallRadius(c.u, y + 0.5, params.ballRadius);
        yStep = stepAt(params, c, r ? static_cast<float>(*r) : 0.f, y, h, yEnd);
        nextCheck = y + kChunk;
      }
      const uint8_t* px = c.col + static_cast<std::size_t>(y) * c.rowStep;
      const uint8_t cls = static_cast<uint8_t>(color.classify(px[0], px[1], px[3]));
      if(cls != current)
      {
        if(current != 255)
          emit(segStart, y, current);
        current = cls;
        segStart = y;
      }
      y += yStep;
    }
    const int stop = std::min(y, yEnd);
    if(current != 255)
      emit(segStart, stop, current);
    return stop;
  });
}
}  // namespace eeball
