#pragma once
// NAO V6 forward kinematics: the torso's pose over the ground from the IMU and the supporting
// leg, and each camera's camera-to-ground pose through the neck (as the SPL teams'
// TorsoMatrixProvider and CameraMatrixProvider compute them). docs/robot.md derives the chain.
//
// Frames: torso frame x forward, y left, z up, origin at the torso centre (NAO documentation);
// robot ground frame: origin on the ground below the torso, z up along gravity, x forward
// (torso yaw 0); camera frame x along the optical axis, y left, z up (messages/image_t.lcm).
// Joint signs as in the NAO documentation: every joint rotates positively about its axis.
#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

namespace eeball::kinematics
{
/// Joint indices in LoLA's order (messages/robot_state_t.lcm); 25 joints, RHipYawPitch is LHipYawPitch.
enum Joint : int
{
  headYaw, headPitch,
  lShoulderPitch, lShoulderRoll, lElbowYaw, lElbowRoll, lWristYaw,
  lHipYawPitch, lHipRoll, lHipPitch, lKneePitch, lAnklePitch, lAnkleRoll,
  rHipRoll, rHipPitch, rKneePitch, rAnklePitch, rAnkleRoll,
  rShoulderPitch, rShoulderRoll, rElbowYaw, rElbowRoll, rWristYaw,
  lHand, rHand,
  numJoints
};
const char* jointName(int joint);                            ///< "HeadYaw", ... as in the NAO documentation
bool jointFromName(const std::string& name, int& joint);     ///< inverse of jointName

enum class Support : int8_t { left = 0, right = 1, both = 2 };  ///< robot_state_t.SUPPORT_*
enum class Camera : int8_t { top = 0, bottom = 1 };

/// Link lengths and camera mounts of a NAO V6 (Aldebaran's published figures), metres and radians.
struct NaoDimensions
{
  double neckOffsetZ = 0.1265;   ///< head yaw/pitch joints above the torso origin
  double hipOffsetY = 0.050;     ///< hip joints beside ...
  double hipOffsetZ = 0.085;     ///< ... and below the torso origin
  double thighLength = 0.100;
  double tibiaLength = 0.1029;
  double footHeight = 0.04519;   ///< ankle joints above the sole
  Eigen::Vector3d topCameraOffset{0.05871, 0.0, 0.06364};     ///< in the head frame
  double topCameraTilt = 0.0209;                              ///< down (about the head's y)
  Eigen::Vector3d bottomCameraOffset{0.05071, 0.0, 0.01774};
  double bottomCameraTilt = 0.6929;
};

/// Per-robot corrections (config/robot/calibration.toml), radians: added rotations of each camera
/// about its own axes (roll about x, pitch about y, yaw about z) and a body tilt added to the IMU.
struct CameraCalibration
{
  double cameraRoll[2] = {0, 0};   ///< [top, bottom]
  double cameraPitch[2] = {0, 0};  ///< + looks further down
  double cameraYaw[2] = {0, 0};    ///< + looks further left
  double bodyRoll = 0;
  double bodyPitch = 0;            ///< + the torso leans further forward than the IMU says
};

/// One measured robot state (robot_state_t).
struct RobotState
{
  int64_t utime = 0;
  std::array<double, numJoints> joints{};
  double torsoRoll = 0, torsoPitch = 0;   ///< IMU, rad: R = RotY(pitch) * RotX(roll)
  Support support = Support::both;
  Eigen::Vector3d odometry = Eigen::Vector3d::Zero();  ///< x (m), y (m), rotation (rad) over the ground
  bool finite() const;   ///< joints, IMU angles and odometry are all finite
};

/// The sole's pose (its centre below the ankle, on the sole's plane) in the torso frame.
Eigen::Isometry3d soleInTorso(const RobotState& state, bool left, const NaoDimensions& d = {});
/// The torso in the robot ground frame: IMU (+ body tilt) rotation, height from the supporting
/// sole (with double support the lower one), origin below the torso.
Eigen::Isometry3d torsoToGround(const RobotState& state, const NaoDimensions& d = {}, const CameraCalibration& c = {});
/// A camera in the torso frame (head yaw, head pitch, mount, tilt, calibration).
Eigen::Isometry3d cameraInTorso(const RobotState& state, Camera camera, const NaoDimensions& d = {},
                                const CameraCalibration& c = {});
/// camera -> robot ground frame: what image_t.rotation/translation and CameraMatrix hold.
Eigen::Isometry3d cameraToGround(const RobotState& state, Camera camera, const NaoDimensions& d = {},
                                 const CameraCalibration& c = {});
} // namespace eeball::kinematics
