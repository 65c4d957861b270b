#include "eeball/perception/ScanLineScanner.h"

#include <algorithm>
#include <cmath>
#include <optional>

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

void ScanLineScanner::plan(const geometry::CameraModel& camera, int columns, int spacing, int h)
{
  plans.clear();
  checks.clear();
  const int maxLevel = std::max(0, params.maxLevel);
  const int maxStep = std::max(1, params.maxYStep);
  // Four columns at a time: a column's checks form one chain of divisions and square roots (the next
  // check row depends on this one's radius), so four interleaved chains keep the dividers busy
  // where one would wait on each result. Same rows, same values as walking one column at a time.
  constexpr int kLanes = static_cast<int>(std::tuple_size_v<decltype(laneChecks)>);
  struct Lane
  {
    std::optional<geometry::ColumnRadius> radiusAt;
    std::optional<double> radius;  ///< at the lane's next check row y
    float rStop = 0.f;
    int y = 0, yEnd = 0;
    bool active = false;
  };
  Lane lanes[kLanes];
  for(int i0 = 0; i0 < columns; i0 += kLanes)
  {
    const int n = std::min(kLanes, columns - i0);
    int active = 0;
    ColumnPlan group[kLanes];
    for(int k = 0; k < n; ++k)
    {
      const int i = i0 + k;
      // the first and the last column run fully, so balls cut by the left or right border are seen
      int level = maxLevel;
      if(i != 0 && i != columns - 1)
        level = std::min(maxLevel, __builtin_ctz(static_cast<unsigned>(i)));
      const int x = i * spacing + spacing / 2;
      const double u = x + 0.5;
      const int yTop = clampedInt(std::ceil(camera.firstRowBelowHorizon(u)), 0, h);
      Lane& l = lanes[k];
      laneChecks[k].clear();
      group[k] = {x, level, yTop, h, 0, 0};
      l.active = yTop < h;
      if(!l.active)
        continue;
      ++active;
      // radius threshold beyond which the next coarser column set is dense enough
      const float coarser = static_cast<float>(spacing << (level + 1));
      l.rStop = level < maxLevel ? coarser / params.spacingPerRadius : 1e9f;
      l.radiusAt.emplace(camera, u, params.ballRadius);
      l.y = yTop;
      l.yEnd = h;
      l.radius = l.radiusAt->at(yTop + 0.5);
    }
    while(active > 0)
      for(int k = 0; k < n; ++k)
      {
        Lane& l = lanes[k];
        if(!l.active)
          continue;
        const float rr = l.radius ? static_cast<float>(*l.radius) : 0.f;
        if(rr >= l.rStop && l.yEnd == h)
          l.yEnd = clampedInt(l.y + std::ceil(l.rStop) + 1.0, l.y + 1, h);  // finish the ball just crossing
        const int step = clampedInt(params.yStepPerRadius * rr, 1, maxStep);
        laneChecks[k].push_back({l.y, step});
        const int next = l.y + (16 + step - 1) / step * step;  // the first sample row at or after y + 16
        if(next < l.yEnd)
        {
          l.y = next;
          l.radius = l.radiusAt->at(next + 0.5);
        }
        else
        {
          l.active = false;
          --active;
        }
      }
    for(int k = 0; k < n; ++k)
      if(group[k].yTop < h)
      {
        group[k].yEnd = lanes[k].yEnd;
        group[k].firstCheck = static_cast<uint32_t>(checks.size());
        group[k].checkCount = static_cast<uint32_t>(laneChecks[k].size());
        checks.insert(checks.end(), laneChecks[k].begin(), laneChecks[k].end());
        plans.push_back(group[k]);
      }
  }
}

void ScanLineScanner::scan(const Image& image, const geometry::CameraModel& camera, const FieldColor& color,
                           ScanLines& out)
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
  plan(camera, w / spacing, spacing, h);
  const size_t rowStep = image.yuyv.step[0];
  const uint8_t* base = image.yuyv.data;

  for(const ColumnPlan& c : plans)
  {
    ScanLines::Line line;
    line.x = static_cast<int16_t>(c.x);
    line.yTop = static_cast<int16_t>(c.yTop);
    line.level = static_cast<uint8_t>(c.level);
    line.firstSegment = static_cast<uint32_t>(out.segments.size());

    const uint8_t* col = base + 2 * c.x;                 // Y of pixel x
    const uint8_t* chroma = base + 4 * (c.x / 2) + 1;    // U of the pair; V at +2
    const Check* check = checks.data() + c.firstCheck;
    const Check* lastCheck = check + (c.checkCount - 1);
    const int yEnd = c.yEnd;
    int y = c.yTop;
    int yStep = check->step;
    int nextCheck = check == lastCheck ? h : check[1].row;
    uint8_t current = 255;
    int segStart = y;
    while(y < yEnd)
    {
      if(y >= nextCheck)  // the walk meets every check row: it was planned with these steps
      {
        ++check;
        yStep = check->step;
        nextCheck = check == lastCheck ? h : check[1].row;
      }
      const size_t off = static_cast<size_t>(y) * rowStep;
      const uint8_t cl = static_cast<uint8_t>(color.classify(col[off], chroma[off], chroma[off + 2]));
      if(cl != current)
      {
        if(current != 255)
          out.segments.push_back({static_cast<int16_t>(segStart), static_cast<int16_t>(y), static_cast<ColorClass>(current)});
        current = cl;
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
  out.valid = !out.lines.empty();
}
}  // namespace eeball
