#include "eeball/perception/FieldBoundaryDetector.h"

#include <algorithm>

namespace eeball
{
void FieldBoundaryDetector::detect(const ScanLines& lines, int imageWidth, FieldBoundary& out)
{
  out.points.clear();
  out.valid = false;
  if(!lines.valid || lines.lines.empty())
    return;
  spots.clear();
  int scanned = 0, withField = 0, full = 0;
  const int bottom = lines.lines.empty() ? 0 : std::max_element(lines.lines.begin(), lines.lines.end(),
    [](const ScanLines::Line& a, const ScanLines::Line& b) { return a.yBottom < b.yBottom; })->yBottom;
  for(const ScanLines::Line& line : lines.lines)
  {
    ++scanned;
    // the share of field is judged on the columns scanned down to the bottom
    const bool isFull = line.yBottom >= bottom;
    full += isFull;
    for(uint32_t s = 0; s < line.segmentCount; ++s)
    {
      const ScanLines::Segment& seg = lines.segments[line.firstSegment + s];
      if(seg.color == ColorClass::field && seg.yEnd - seg.yStart >= params.minFieldRun)
      {
        spots.push_back({static_cast<float>(line.x) + 0.5f, static_cast<float>(seg.yStart)});
        withField += isFull;
        break;
      }
    }
  }
  if(scanned == 0 || spots.size() < 2 || full == 0 || static_cast<float>(withField) < params.minColumnsWithField * full)
    return;
  // lower hull (monotone chain) of the spots, sorted by x already
  std::vector<FieldBoundary::Point>& hull = out.points;
  for(const auto& p : spots)
  {
    while(hull.size() >= 2)
    {
      const auto& a = hull[hull.size() - 2];
      const auto& b = hull.back();
      // keep b only if a -> b -> p turns so that b lies below (smaller y than) the chord a-p
      const float cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
      if(cross <= 0.f)
        hull.pop_back();
      else
        break;
    }
    hull.push_back(p);
  }
  for(auto& p : hull)
    p.y = std::max(0.f, p.y - params.margin);
  // extend horizontally to the image borders
  if(hull.front().x > 0.f)
    hull.insert(hull.begin(), {0.f, hull.front().y});
  if(hull.back().x < imageWidth)
    hull.push_back({static_cast<float>(imageWidth), hull.back().y});
  out.valid = true;
}
}  // namespace eeball
