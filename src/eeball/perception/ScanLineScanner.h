#pragma once
// Vertical scan lines below the horizon, colour-classified and run-length
// encoded. Columns are spaced `spacing` px apart; a column of level k (every
// 2^k-th column, up to maxLevel) is scanned down to where the expected ball
// radius makes the next coarser column set dense enough, so near the horizon
// (small balls) all columns run, further down only the coarse ones.
#include "eeball/perception/geometry/CameraGeometry.h"
#include "eeball/representations/BallSpecification.h"
#include "eeball/representations/FieldColor.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ScanLines.h"

namespace eeball
{
struct ScanLineParams
{
  int spacing = 4;               ///< px between level-0 columns (even)
  int maxLevel = 4;              ///< coarsest columns: spacing * 2^maxLevel apart, always scanned fully
  float spacingPerRadius = 1.0f; ///< a column set of spacing S suffices where S <= this * expected radius
  float yStepPerRadius = 0.15f;  ///< vertical step along a column: max(1, this * expected radius) ...
  int maxYStep = 4;              ///< ... at most this
  float ballRadius = static_cast<float>(BallSpecification::radius);  ///< m (config/ball.toml)

  template<class V> void visit(V&& v)
  {
    v("spacing", spacing, 2, 64);
    v("maxLevel", maxLevel, 0, 6);
    v("spacingPerRadius", spacingPerRadius, 0.1f, 10.f);
    v("yStepPerRadius", yStepPerRadius, 0.f, 2.f);
    v("maxYStep", maxYStep, 1, 16);
    v("ballRadius", ballRadius, 0.01f, 1.f);
  }
};

class ScanLineScanner
{
public:
  ScanLineParams params;
  void scan(const Image& image, const geometry::CameraModel& camera, const FieldColor& color, ScanLines& out) const;
};
}  // namespace eeball
