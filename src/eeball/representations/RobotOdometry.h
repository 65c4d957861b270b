#pragma once
// The robot's odometry at the time of a ball-model update, as the localization process
// reads it from ROBOT_STATE (robot_state_t: odometry_x, odometry_y, odometry_rotation),
// interpolated to the update's time. Written by the process before each update.
//
// Odometry frame: fixed on the ground where odometry started, x forward at that moment,
// y left, rotation counter-clockwise seen from above. Only differences between two updates
// matter (the robot's motion in between), and only within one segment.
#include <Eigen/Core>
#include <cstdint>

struct RobotOdometry
{
  bool valid = false;              ///< false: no (recent) robot state: old logs, motion not running
  int64_t utime = 0;               ///< the time this pose holds for, µs (the update's time)
  int64_t segment = 0;             ///< +1 whenever the odometry restarted (publisher restart,
                                   ///< time or seq going backwards): no delta across segments
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  ///< torso position in the odometry frame, m
  double rotation = 0.0;           ///< torso heading in the odometry frame, rad
};
