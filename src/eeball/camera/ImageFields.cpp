#include "eeball/camera/ImageFields.h"

#include <algorithm>
#include <iterator>

namespace eeball::camera
{
void fillIntrinsics(spl::image_t& m, const Intrinsics& ref)
{
  const Intrinsics i = ref.scaledTo(m.width, m.height);
  m.fx = i.fx;
  m.fy = i.fy;
  m.cx = i.cx;
  m.cy = i.cy;
}

void setPose(spl::image_t& m, const Eigen::Isometry3d& pose)
{
  const Eigen::Matrix3d r = pose.rotation();
  for(int row = 0; row < 3; ++row)
    for(int col = 0; col < 3; ++col)
      m.rotation[row * 3 + col] = r(row, col);
  for(int i = 0; i < 3; ++i)
    m.translation[i] = pose.translation()[i];
}

void clearPose(spl::image_t& m)
{
  std::fill(std::begin(m.rotation), std::end(m.rotation), 0.0);
  std::fill(std::begin(m.translation), std::end(m.translation), 0.0);
}
} // namespace eeball::camera
