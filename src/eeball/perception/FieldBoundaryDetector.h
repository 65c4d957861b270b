#pragma once
// Field boundary from the scan lines: per column the top of the topmost field
// segment that is long enough, then the greatest convex minorant (in image
// rows, y down) of these spots, so obstacles that hide the boundary do not
// pull it down. Columns without field are ignored; too few -> invalid.
#include "eeball/representations/FieldBoundary.h"
#include "eeball/representations/ScanLines.h"

namespace eeball
{
struct FieldBoundaryParams
{
  int minFieldRun = 6;             ///< px of field in one segment to count as field
  float minColumnsWithField = 0.15f;  ///< share of scanned columns that must show field
  int margin = 0;                  ///< px the boundary is moved up (towards the image top)

  template<class V> void visit(V&& v)
  {
    v("minFieldRun", minFieldRun, 1, 100);
    v("minColumnsWithField", minColumnsWithField, 0.f, 1.f);
    v("margin", margin, 0, 100);
  }
};

class FieldBoundaryDetector
{
public:
  FieldBoundaryParams params;
  void detect(const ScanLines& lines, int imageWidth, FieldBoundary& out);

private:
  std::vector<FieldBoundary::Point> spots;  ///< reused
};
}  // namespace eeball
