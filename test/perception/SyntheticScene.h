#pragma once
// A tiny ray-casting renderer for the perception tests: a green carpet with
// white lines that ends at a grey wall, and balls (white with dark pentagon
// spots), seen from a pinhole camera with the project's conventions.
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "eeball/image/YuyvConversion.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"

namespace synthetic
{
struct Ball
{
  Eigen::Vector3d centre{2.0, 0.0, 0.05};  ///< robot coordinates, m
  double radius = 0.05;
};

struct Scene
{
  double carpetEnd = 5.0;                 ///< carpet ends at robot x = carpetEnd (wall beyond)
  std::vector<double> linesX{1.5};        ///< white lines across the view (x = const)
  std::vector<double> linesY{-1.0};       ///< white lines along the view (y = const)
  double lineWidth = 0.05;
  std::vector<Ball> balls;
  double light = 1.0;                     ///< brightness factor
  cv::Vec3d grass{40, 140, 50}, white{235, 235, 235}, dark{25, 25, 25}, wall{120, 120, 135};
};

/// Camera at height h above the ground at the robot origin, pitched down by
/// pitch (rad, positive = down), yawed by yaw, rolled by roll.
inline CameraMatrix pose(double height, double pitch, double yaw = 0.0, double roll = 0.0)
{
  CameraMatrix m;
  m.cameraToRobot = Eigen::Isometry3d::Identity();
  m.cameraToRobot.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
  m.cameraToRobot.translation() = Eigen::Vector3d(0, 0, height);
  m.valid = true;
  return m;
}

inline CameraInfo info(int w = 640, int h = 480, double f = 560.0)
{
  CameraInfo i;
  i.width = w;
  i.height = h;
  i.fx = f;
  i.fy = f;
  i.cx = w / 2.0;
  i.cy = h / 2.0;
  i.valid = true;
  return i;
}

inline bool spotAt(const Eigen::Vector3d& n)
{
  static const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  static std::vector<Eigen::Vector3d> dirs = [] {
    std::vector<Eigen::Vector3d> d;
    for(int a = -1; a <= 1; a += 2)
      for(int b = -1; b <= 1; b += 2)
      {
        d.push_back(Eigen::Vector3d(0, a, b * phi).normalized());
        d.push_back(Eigen::Vector3d(a, b * phi, 0).normalized());
        d.push_back(Eigen::Vector3d(b * phi, 0, a).normalized());
      }
    return d;
  }();
  for(const auto& d : dirs)
    if(n.dot(d) > 0.93)
      return true;
  return false;
}

/// Renders RGB (CV_8UC3) with one ray per pixel centre.
inline cv::Mat renderRgb(const Scene& s, const CameraInfo& ci, const CameraMatrix& cm)
{
  cv::Mat rgb(ci.height, ci.width, CV_8UC3);
  const Eigen::Matrix3d R = cm.cameraToRobot.linear();
  const Eigen::Vector3d t = cm.cameraToRobot.translation();
  for(int py = 0; py < ci.height; ++py)
    for(int px = 0; px < ci.width; ++px)
    {
      const double u = px + 0.5, v = py + 0.5;
      const Eigen::Vector3d d = (R * Eigen::Vector3d(1.0, (ci.cx - u) / ci.fx, (ci.cy - v) / ci.fy)).normalized();
      double best = 1e30;
      cv::Vec3d col = s.wall;
      if(d.z() < 0)
      {
        const double tg = -t.z() / d.z();
        const Eigen::Vector3d g = t + tg * d;
        if(g.x() < s.carpetEnd)
        {
          best = tg;
          col = s.grass * (1.0 + 0.06 * std::sin(g.x() * 7.0) * std::cos(g.y() * 5.0));
          for(double lx : s.linesX)
            if(std::abs(g.x() - lx) < s.lineWidth / 2)
              col = s.white;
          for(double ly : s.linesY)
            if(std::abs(g.y() - ly) < s.lineWidth / 2 && g.x() > 0)
              col = s.white;
        }
      }
      for(const Ball& b : s.balls)
      {
        const Eigen::Vector3d oc = t - b.centre;
        const double bb = oc.dot(d), cc = oc.squaredNorm() - b.radius * b.radius;
        const double disc = bb * bb - cc;
        if(disc < 0)
          continue;
        const double tb = -bb - std::sqrt(disc);
        if(tb > 0 && tb < best)
        {
          best = tb;
          const Eigen::Vector3d n = (t + tb * d - b.centre).normalized();
          col = (spotAt(n) ? s.dark : s.white) * (0.75 + 0.25 * std::max(0.0, n.z()));
        }
      }
      col *= s.light;
      rgb.at<cv::Vec3b>(py, px) = cv::Vec3b(cv::saturate_cast<uint8_t>(col[0]), cv::saturate_cast<uint8_t>(col[1]),
                                            cv::saturate_cast<uint8_t>(col[2]));
    }
  return rgb;
}

inline Image toImage(const cv::Mat& rgb)
{
  Image img;
  eeball::rgbToYuyv(rgb, img.yuyv);
  img.valid = true;
  return img;
}

inline Image render(const Scene& s, const CameraInfo& ci, const CameraMatrix& cm) { return toImage(renderRgb(s, ci, cm)); }
}  // namespace synthetic
