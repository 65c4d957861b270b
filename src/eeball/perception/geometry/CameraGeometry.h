#pragma once
// Projections between the image and the robot's ground frame (Eigen).
// Conventions as in messages/image_t.lcm: camera frame x along the optical
// axis, y left, z up; p_cam = (x, y, z) projects to u = cx - fx*y/x,
// v = cy - fy*z/x; p_robot = R * p_cam + t. Image coordinates are continuous:
// pixel index i covers [i, i + 1), so its centre is at i + 0.5.
#include <optional>

#include <Eigen/Geometry>

#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"

namespace eeball::geometry
{
/// Everything needed to project, checked once per frame.
struct CameraModel
{
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< camera to robot
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  bool valid = false;

  /// Fills the model; returns false (and valid = false) when the receiver marked
  /// the intrinsics or the pose invalid, for non-finite values, non-positive
  /// focal lengths or image size, a rotation that is not orthonormal, or a
  /// camera that is not above the ground.
  bool set(const CameraInfo& info, const CameraMatrix& matrix);

  /// Ray direction (not normalised) through image point (u, v), in robot coordinates:
  /// R * (1, (cx - u) / fx, (cy - v) / fy), written as a sum of columns so that every coefficient
  /// is (R(i,0) + R(i,1) * a) + R(i,2) * b whatever Eigen's product kernels do (ColumnRadius
  /// keeps the first part per column and gets the same bits).
  Eigen::Vector3d rayDirection(double u, double v) const
  {
    return R.col(0) + R.col(1) * ((cx - u) / fx) + R.col(2) * ((cy - v) / fy);
  }

  /// Intersection of the ray through (u, v) with the horizontal plane z = height,
  /// in robot coordinates; none when the ray does not hit the plane in front.
  std::optional<Eigen::Vector3d> imageToPlane(double u, double v, double height = 0.0) const;

  /// Image position of a point in robot coordinates; none when it is not in
  /// front of the camera.
  std::optional<Eigen::Vector2d> robotToImage(const Eigen::Vector3d& p) const;

  /// Radius in px of a sphere with the given radius whose centre is at p (robot coordinates):
  /// fx * r / sqrt(d^2 - r^2), d = distance from the camera (the image radius of
  /// the sphere's silhouette on the optical axis).
  std::optional<double> sphereRadiusInImage(const Eigen::Vector3d& p, double radius) const;

  /// Expected image radius of a ball of radius ballRadius lying on the ground
  /// whose centre appears at (u, v): intersect the ray with the plane
  /// z = ballRadius, then sphereRadiusInImage. None above the horizon.
  std::optional<double> expectedBallRadius(double u, double v, double ballRadius) const;

  /// The image row at column u where the ray is parallel to the plane
  /// z = planeHeight (the horizon for planeHeight = 0 seen from far away is
  /// the same line; for a plane below the camera the horizon of the plane is
  /// the line of rays with zero vertical component). Returns false when the
  /// horizon is vertical in the image (camera rolled by 90 degrees).
  bool horizonRow(double u, double& v) const;

  /// True when the ray through (u, v) points downwards (below the horizon).
  bool belowHorizon(double u, double v) const { return rayDirection(u, v).z() < 0.0; }

  /// First row (continuous) at column u that is below the horizon, clamped to
  /// [0, height]; height when the whole column is above the horizon.
  double firstRowBelowHorizon(double u) const;
};

/// CameraModel::expectedBallRadius along one image column u, with the column's part of the ray
/// (everything but the row's term) computed once; the plane hit and the sphere radius are the same
/// functions imageToPlane and sphereRadiusInImage use, so the results are the same bit for bit
/// (ctest perception.geometry.column_radius); expectedBallRadius itself is computed through it.
class ColumnRadius
{
public:
  ColumnRadius(const CameraModel& camera, double u, double ballRadius);
  /// == camera.expectedBallRadius(u, v, ballRadius)
  std::optional<double> at(double v) const;

private:
  Eigen::Vector3d columnTerm;  ///< R.col(0) + R.col(1) * (cx - u) / fx
  Eigen::Vector3d rowTerm;     ///< R.col(2): the row adds rowTerm * (cy - v) / fy
  Eigen::Vector3d t;
  double cy, fy, fx, radius;
  bool valid;
};
}  // namespace eeball::geometry
