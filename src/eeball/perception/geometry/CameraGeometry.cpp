#include "eeball/perception/geometry/CameraGeometry.h"

#include <algorithm>
#include <cmath>

namespace eeball::geometry
{
bool CameraModel::set(const CameraInfo& info, const CameraMatrix& matrix)
{
  valid = false;
  fx = info.fx;
  fy = info.fy;
  cx = info.cx;
  cy = info.cy;
  width = info.width;
  height = info.height;
  R = matrix.cameraToRobot.linear();
  t = matrix.cameraToRobot.translation();
  if(!info.valid || !matrix.valid)
    return false;
  if(!(std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy)))
    return false;
  // focal lengths far outside any real camera (NAO: ~600 px) make radii and horizon rows overflow
  if(!(fx >= 1 && fx <= 1e5 && fy >= 1 && fy <= 1e5 && width > 0 && height > 0))
    return false;
  if(!R.allFinite() || !t.allFinite())
    return false;
  if((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 || R.determinant() < 0)
    return false;
  if(!(t.z() > 0.0))
    return false;
  valid = true;
  return true;
}

std::optional<Eigen::Vector3d> CameraModel::imageToPlane(double u, double v, double h) const
{
  if(!valid)
    return std::nullopt;
  const Eigen::Vector3d d = rayDirection(u, v);
  const double dz = d.z();
  const double dh = h - t.z();
  // must go towards the plane
  if(std::abs(dz) < 1e-12 || dh / dz <= 0.0)
    return std::nullopt;
  const Eigen::Vector3d p = t + d * (dh / dz);
  if(!p.allFinite())
    return std::nullopt;
  return p;
}

std::optional<Eigen::Vector2d> CameraModel::robotToImage(const Eigen::Vector3d& p) const
{
  if(!valid)
    return std::nullopt;
  const Eigen::Vector3d c = R.transpose() * (p - t);
  if(!(c.x() > 1e-9))
    return std::nullopt;
  return Eigen::Vector2d(cx - fx * c.y() / c.x(), cy - fy * c.z() / c.x());
}

std::optional<double> CameraModel::sphereRadiusInImage(const Eigen::Vector3d& p, double r) const
{
  if(!valid)
    return std::nullopt;
  const Eigen::Vector3d e = p - t;
  const double d2 = e.x() * e.x() + e.y() * e.y() + e.z() * e.z();  // in this order (ColumnRadius)
  if(!(d2 > r * r * 1.0001))
    return std::nullopt;
  const double radius = fx * r / std::sqrt(d2 - r * r);
  if(!std::isfinite(radius))  // overflow for extreme poses or radii: no usable estimate
    return std::nullopt;
  return radius;
}

std::optional<double> CameraModel::expectedBallRadius(double u, double v, double ballRadius) const
{
  return ColumnRadius(*this, u, ballRadius).at(v);
}

ColumnRadius::ColumnRadius(const CameraModel& camera, double u, double ballRadius)
{
  valid = camera.valid;
  // rayDirection is (R.col(0) + R.col(1) * a) + R.col(2) * b: the first part does not depend on the row
  const double a = (camera.cx - u) / camera.fx;
  const Eigen::Matrix3d& R = camera.R;
  c0x = R(0, 0) + R(0, 1) * a;
  c0y = R(1, 0) + R(1, 1) * a;
  c0z = R(2, 0) + R(2, 1) * a;
  r02 = R(0, 2);
  r12 = R(1, 2);
  r22 = R(2, 2);
  tx = camera.t.x();
  ty = camera.t.y();
  tz = camera.t.z();
  cy = camera.cy;
  fy = camera.fy;
  fx = camera.fx;
  radius = ballRadius;
  dh = ballRadius - tz;
}

std::optional<double> ColumnRadius::at(double v) const
{
  if(!valid)
    return std::nullopt;
  // imageToPlane(u, v, radius)
  const double b = (cy - v) / fy;
  const double dx = c0x + r02 * b, dy = c0y + r12 * b, dz = c0z + r22 * b;
  if(std::abs(dz) < 1e-12 || dh / dz <= 0.0)
    return std::nullopt;
  const double s = dh / dz;
  const double px = tx + dx * s, py = ty + dy * s, pz = tz + dz * s;
  if(!(std::isfinite(px) && std::isfinite(py) && std::isfinite(pz)))
    return std::nullopt;
  // sphereRadiusInImage(p, radius)
  const double ex = px - tx, ey = py - ty, ez = pz - tz;
  const double d2 = ex * ex + ey * ey + ez * ez;
  if(!(d2 > radius * radius * 1.0001))
    return std::nullopt;
  const double r = fx * radius / std::sqrt(d2 - radius * radius);
  if(!std::isfinite(r))  // overflow for extreme poses or radii: no usable estimate
    return std::nullopt;
  return r;
}

bool CameraModel::horizonRow(double u, double& v) const
{
  // d.z = R20 + R21 * (cx - u) / fx + R22 * (cy - v) / fy = 0
  if(!valid || std::abs(R(2, 2)) < 1e-9)
    return false;
  v = cy + fy * (R(2, 0) + R(2, 1) * (cx - u) / fx) / R(2, 2);
  return std::isfinite(v);
}

double CameraModel::firstRowBelowHorizon(double u) const
{
  if(!valid)
    return height;
  // d.z decreases with v when R22 > 0 (camera upright): rows below the horizon row point down.
  double hv;
  if(!horizonRow(u, hv))
  {
    // horizon vertical in the image: the column is either all below or all above
    return belowHorizon(u, 0.5 * height) ? 0.0 : static_cast<double>(height);
  }
  if(R(2, 2) > 0)  // upright: below horizon means v > hv
    return std::clamp(hv, 0.0, static_cast<double>(height));
  // upside down camera: below the horizon means v < hv; we only handle the upright case
  // for scanning from the top; report the whole column when the top row points down.
  return belowHorizon(u, 0.5) ? 0.0 : static_cast<double>(height);
}
}  // namespace eeball::geometry
