#include "eeball/perception/geometry/CameraGeometry.h"

#include <algorithm>
#include <cmath>

namespace eeball::geometry
{
namespace
{
/// Where the ray t + s * d (s > 0) meets the plane z = h; none when it does not go towards it.
/// One implementation for imageToPlane and ColumnRadius, so both give the same bits.
std::optional<Eigen::Vector3d> planeHit(const Eigen::Vector3d& t, const Eigen::Vector3d& d, double h)
{
  const double dz = d.z();
  const double dh = h - t.z();
  if(std::abs(dz) < 1e-12 || dh / dz <= 0.0)
    return std::nullopt;
  const Eigen::Vector3d p = t + d * (dh / dz);
  if(!p.allFinite())
    return std::nullopt;
  return p;
}

/// fx * r / sqrt(d^2 - r^2) for a sphere at p seen from t; one implementation for
/// sphereRadiusInImage and ColumnRadius.
std::optional<double> sphereRadius(double fx, const Eigen::Vector3d& t, const Eigen::Vector3d& p, double r)
{
  const Eigen::Vector3d e = p - t;
  const double d2 = e.x() * e.x() + e.y() * e.y() + e.z() * e.z();
  if(!(d2 > r * r * 1.0001))
    return std::nullopt;
  const double radius = fx * r / std::sqrt(d2 - r * r);
  if(!std::isfinite(radius))  // overflow for extreme poses or radii: no usable estimate
    return std::nullopt;
  return radius;
}
}  // namespace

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
  return planeHit(t, rayDirection(u, v), h);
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
  return sphereRadius(fx, t, p, r);
}

std::optional<double> CameraModel::expectedBallRadius(double u, double v, double ballRadius) const
{
  return ColumnRadius(*this, u, ballRadius).at(v);
}

ColumnRadius::ColumnRadius(const CameraModel& camera, double u, double ballRadius)
    : rowTerm(camera.R.col(2)), t(camera.t), cy(camera.cy), fy(camera.fy), fx(camera.fx), radius(ballRadius),
      valid(camera.valid)
{
  // rayDirection is (R.col(0) + R.col(1) * a) + R.col(2) * b: the first part does not depend on the row
  columnTerm = camera.R.col(0) + camera.R.col(1) * ((camera.cx - u) / camera.fx);
}

std::optional<double> ColumnRadius::at(double v) const
{
  if(!valid)
    return std::nullopt;
  const auto p = planeHit(t, columnTerm + rowTerm * ((cy - v) / fy), radius);
  if(!p)
    return std::nullopt;
  return sphereRadius(fx, t, *p, radius);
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
