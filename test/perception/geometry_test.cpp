// Image <-> ground projection, expected ball radius and the horizon, against
// hand-computed values.
#include <cmath>
#include <cstring>
#include <random>

#include "../common/Check.h"
#include "SyntheticScene.h"
#include "eeball/perception/geometry/CameraGeometry.h"

using eeball::geometry::CameraModel;

static void roundTrip()
{
  const double pitch = 45.0 * M_PI / 180.0;
  CameraModel cam;
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, pitch)));
  // the optical axis (pixel centre of the image) meets the ground 0.5 m ahead
  auto g = cam.imageToPlane(320, 240, 0.0);
  CHECK(g.has_value());
  if(g)
  {
    CHECK_NEAR(g->x(), 0.5, 1e-9);
    CHECK_NEAR(g->y(), 0.0, 1e-9);
    CHECK_NEAR(g->z(), 0.0, 1e-9);
  }
  // a point to the left of the axis appears left of the centre: u = cx - fx * y / x
  auto p = cam.robotToImage(Eigen::Vector3d(0.5, 0.1, 0.0));
  CHECK(p.has_value());
  if(p)
  {
    // camera coordinates: x = 0.5*cos45 + 0.5*sin45 = 0.7071, y = 0.1, z = 0 -> u = 320 - 560*0.1/0.7071
    CHECK_NEAR(p->x(), 320.0 - 560.0 * 0.1 / std::sqrt(0.5), 1e-9);
    CHECK_NEAR(p->y(), 240.0, 1e-9);
  }
  // round trip over the image, on the ground and at ball-centre height
  int n = 0;
  for(double v = 0.5; v < 480; v += 37.3)
    for(double u = 0.5; u < 640; u += 41.7)
      for(double h : {0.0, 0.05})
      {
        auto q = cam.imageToPlane(u, v, h);
        if(!q)
          continue;
        ++n;
        CHECK_NEAR(q->z(), h, 1e-9);
        auto back = cam.robotToImage(*q);
        CHECK(back.has_value());
        if(back)
        {
          CHECK_NEAR(back->x(), u, 1e-6);
          CHECK_NEAR(back->y(), v, 1e-6);
        }
      }
  CHECK(n > 300);
  // translation and yaw: camera at (1, 2, 0.5) yawed by 90 degrees, looking along +y
  CameraMatrix m = synthetic::pose(0.5, pitch, M_PI / 2);
  m.cameraToRobot.translation() = Eigen::Vector3d(1, 2, 0.5);
  CHECK(cam.set(synthetic::info(), m));
  g = cam.imageToPlane(320, 240, 0.0);
  CHECK(g.has_value());
  if(g)
  {
    CHECK_NEAR(g->x(), 1.0, 1e-9);
    CHECK_NEAR(g->y(), 2.5, 1e-9);
  }
}

static void expectedRadius()
{
  const double pitch = 45.0 * M_PI / 180.0;
  CameraModel cam;
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, pitch)));
  // optical axis meets the plane z = 0.05 at x = 0.45; distance 0.45 * sqrt(2) = 0.636396
  // radius = fx * r / sqrt(d^2 - r^2) = 560 * 0.05 / sqrt(0.405 - 0.0025) = 44.1340
  auto r = cam.expectedBallRadius(320, 240, 0.05);
  CHECK(r.has_value());
  if(r)
    CHECK_NEAR(*r, 44.1340, 1e-3);
  // level camera 0.5 m high: the row 56 px below the centre looks down by atan(0.1):
  // meets z = 0.05 at x = 0.45 / 0.1 = 4.5, d = sqrt(4.5^2 + 0.45^2) = 4.52245;
  // radius = 560 * 0.05 / sqrt(4.52245^2 - 0.0025) = 6.19166
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, 0.0)));
  r = cam.expectedBallRadius(320, 240 + 56, 0.05);
  CHECK(r.has_value());
  if(r)
    CHECK_NEAR(*r, 6.19166, 1e-3);
  // the rendered silhouette of such a ball has that radius (horizontal extent)
  synthetic::Scene s;
  s.linesX.clear();
  s.linesY.clear();
  s.balls.push_back({Eigen::Vector3d(4.5, 0.0, 0.05), 0.05});
  const cv::Mat rgb = synthetic::renderRgb(s, synthetic::info(), synthetic::pose(0.5, 0.0));
  int white = 0;
  for(int x = 0; x < 640; ++x)
  {
    const cv::Vec3b c = rgb.at<cv::Vec3b>(296, x);
    white += c[1] < 100 || c[0] > 100;
  }
  CHECK_NEAR(white, 2 * 6.19, 2.0);
  // the sphere radius from a known centre
  auto rs = cam.sphereRadiusInImage(Eigen::Vector3d(3.0, 0.0, 0.5), 0.05);
  CHECK(rs.has_value());
  if(rs)
    CHECK_NEAR(*rs, 560 * 0.05 / std::sqrt(9.0 - 0.0025), 1e-9);
}

// expectedBallRadius (and ColumnRadius, through which it is computed) against the two public steps
// it stands for, imageToPlane at ball-centre height then sphereRadiusInImage: the same value bit for
// bit, or none on both sides, over random poses (rotations up to the 1e-3 that set() tolerates off
// orthonormal), intrinsics and image points, in and outside the image.
static void columnRadius()
{
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int compared = 0, some = 0, none = 0;
  for(int pose = 0; pose < 400; ++pose)
  {
    CameraInfo ci = synthetic::info();
    ci.fx = 300 + 300 * (unit(rng) + 1);
    ci.fy = ci.fx * (1 + 0.01 * unit(rng));
    ci.cx = 320 + 20 * unit(rng);
    ci.cy = 240 + 20 * unit(rng);
    CameraMatrix m = synthetic::pose(0.3 + 0.3 * (unit(rng) + 1), 0.9 * unit(rng), M_PI * unit(rng), 0.3 * unit(rng));
    m.cameraToRobot.linear() += Eigen::Matrix3d::Random() * 2e-4;
    m.cameraToRobot.translation().x() = unit(rng);
    m.cameraToRobot.translation().y() = unit(rng);
    CameraModel cam;
    if(!cam.set(ci, m))
      continue;
    const double ballRadius = 0.05 + 0.05 * (unit(rng) + 1);
    for(int k = 0; k < 200; ++k)
    {
      const double u = 320 + 500 * unit(rng), v = 240 + 400 * unit(rng);
      std::optional<double> expected;
      if(auto p = cam.imageToPlane(u, v, ballRadius))
        expected = cam.sphereRadiusInImage(*p, ballRadius);
      const auto got = cam.expectedBallRadius(u, v, ballRadius);
      const auto column = eeball::geometry::ColumnRadius(cam, u, ballRadius).at(v);
      ++compared;
      CHECK(got.has_value() == expected.has_value());
      CHECK(column.has_value() == expected.has_value());
      if(expected && got && column)
      {
        ++some;
        // bit for bit where nothing contracts a * b + c into one rounding (no FMA in the build);
        // a build with FMA may round differently in the last place
#ifdef __FMA__
        CHECK_NEAR(*got, *expected, 1e-12 * *expected);
        CHECK_NEAR(*column, *expected, 1e-12 * *expected);
#else
        CHECK(*got == *expected);
        CHECK(*column == *expected);
#endif
      }
      else
        ++none;
    }
  }
  CHECK(compared > 60000);
  CHECK(some > 20000 && none > 5000);  // both outcomes were exercised
  // an invalid model has no radius anywhere
  CameraModel invalid;
  CHECK(!eeball::geometry::ColumnRadius(invalid, 320, 0.05).at(240).has_value());
}

static void horizon()
{
  CameraModel cam;
  // level camera: the horizon is the centre row for every column
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, 0.0)));
  double hv = 0;
  CHECK(cam.horizonRow(10, hv));
  CHECK_NEAR(hv, 240.0, 1e-9);
  CHECK(cam.horizonRow(600, hv));
  CHECK_NEAR(hv, 240.0, 1e-9);
  CHECK_NEAR(cam.firstRowBelowHorizon(100), 240.0, 1e-9);
  // above the horizon: no ground point, no ball radius; below: both
  CHECK(!cam.imageToPlane(320, 200, 0.0).has_value());
  CHECK(!cam.expectedBallRadius(320, 239, 0.05).has_value());
  CHECK(!cam.belowHorizon(320, 239.9));
  CHECK(cam.belowHorizon(320, 240.1));
  CHECK(cam.imageToPlane(320, 241, 0.0).has_value());
  // exactly at the horizon the ray is parallel: none
  CHECK(!cam.imageToPlane(320, 240, 0.0).has_value());
  // pitched down by 10 degrees: horizon at cy - fy * tan(10 deg)
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, 10.0 * M_PI / 180)));
  CHECK(cam.horizonRow(320, hv));
  CHECK_NEAR(hv, 240.0 - 560.0 * std::tan(10.0 * M_PI / 180), 1e-6);
  // pitched down 45 degrees: horizon above the image; the whole column is below it
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, M_PI / 4)));
  CHECK_NEAR(cam.firstRowBelowHorizon(320), 0.0, 1e-9);
  // rolled by 10 degrees: the horizon is tilted; d.z = 0 on it
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, 0.1, 0.0, 10.0 * M_PI / 180)));
  for(double u : {0.0, 320.0, 640.0})
  {
    CHECK(cam.horizonRow(u, hv));
    CHECK_NEAR(cam.rayDirection(u, hv).z(), 0.0, 1e-9);
  }
  double h0, h1;
  cam.horizonRow(0, h0);
  cam.horizonRow(640, h1);
  CHECK_NEAR(std::abs(std::atan2(h1 - h0, 640.0)), 10.0 * M_PI / 180, 1e-3);
  // looking at the sky: everything above the horizon
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, -60.0 * M_PI / 180)));
  CHECK_NEAR(cam.firstRowBelowHorizon(320), 480.0, 1e-9);
  CHECK(!cam.expectedBallRadius(320, 470, 0.05).has_value());
}

static void invalidPoses()
{
  CameraModel cam;
  CameraMatrix m = synthetic::pose(0.5, 0.3);
  m.cameraToRobot.linear()(0, 0) = std::nan("");
  CHECK(!cam.set(synthetic::info(), m));
  CHECK(!cam.imageToPlane(320, 400).has_value());
  m = synthetic::pose(-0.1, 0.3);  // below the ground
  CHECK(!cam.set(synthetic::info(), m));
  m = synthetic::pose(0.5, 0.3);
  m.cameraToRobot.linear() *= 2.0;  // not a rotation
  CHECK(!cam.set(synthetic::info(), m));
  CameraInfo ci = synthetic::info();
  ci.fx = 0;
  CHECK(!cam.set(ci, synthetic::pose(0.5, 0.3)));
  ci = synthetic::info();
  ci.cy = std::numeric_limits<double>::infinity();
  CHECK(!cam.set(ci, synthetic::pose(0.5, 0.3)));
  for(const double f : {1e-300, 0.5, 2e5, 1e300})  // finite but no real camera: radii would overflow
  {
    ci = synthetic::info();
    ci.fx = f;
    CHECK(!cam.set(ci, synthetic::pose(0.5, 0.3)));
    ci = synthetic::info();
    ci.fy = f;
    CHECK(!cam.set(ci, synthetic::pose(0.5, 0.3)));
  }
  CHECK(cam.set(synthetic::info(), synthetic::pose(0.5, 0.3)));
}

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"round_trip", roundTrip},
      {"radius", expectedRadius},
      {"column_radius", columnRadius},
      {"horizon", horizon},
      {"invalid", invalidPoses}};
  return testing_support::runCases(argc, argv, cases);
}
