#pragma once
// Upper limit of the field in the image: a piecewise-linear, convex (seen from
// the field) polyline over the whole image width. Nothing above it is field.
#include <algorithm>
#include <vector>

struct FieldBoundary
{
  struct Point
  {
    float x = 0.f;
    float y = 0.f;
  };
  bool valid = false;            ///< false: no field in view (then nothing is below the boundary)
  std::vector<Point> points;     ///< sorted by x, first at x = 0, last at x = width

  /// Boundary row at column x (interpolated); a large value when invalid.
  float yAt(float x) const
  {
    if(!valid || points.empty())
      return 1e9f;
    if(x <= points.front().x)
      return points.front().y;
    for(size_t i = 1; i < points.size(); ++i)
      if(x <= points[i].x)
      {
        const Point& a = points[i - 1];
        const Point& b = points[i];
        const float t = b.x > a.x ? (x - a.x) / (b.x - a.x) : 0.f;
        return a.y + t * (b.y - a.y);
      }
    return points.back().y;
  }
  bool isBelow(float x, float y, float margin = 0.f) const { return y + margin >= yAt(x); }
};
