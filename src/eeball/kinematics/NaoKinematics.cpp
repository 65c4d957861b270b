#include "eeball/kinematics/NaoKinematics.h"

#include <cmath>

namespace eeball::kinematics
{
namespace
{
const char* const kNames[numJoints] = {
  "HeadYaw", "HeadPitch",
  "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
  "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
  "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
  "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw",
  "LHand", "RHand"};

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d rotation(double angle, const Vector3d& axis)
{
  Isometry3d t = Isometry3d::Identity();
  t.linear() = AngleAxisd(angle, axis).toRotationMatrix();
  return t;
}
Isometry3d translation(const Vector3d& v)
{
  Isometry3d t = Isometry3d::Identity();
  t.translation() = v;
  return t;
}
} // namespace

const char* jointName(int joint) { return joint >= 0 && joint < numJoints ? kNames[joint] : "?"; }

bool jointFromName(const std::string& name, int& joint)
{
  for(int j = 0; j < numJoints; ++j)
    if(name == kNames[j])
    {
      joint = j;
      return true;
    }
  return false;
}

bool RobotState::finite() const
{
  for(double a : joints)
    if(!std::isfinite(a))
      return false;
  return std::isfinite(torsoRoll) && std::isfinite(torsoPitch) && odometry.allFinite();
}

Isometry3d soleInTorso(const RobotState& s, bool left, const NaoDimensions& d)
{
  // One motor drives both HipYawPitch joints; its axis lies in the y-z plane at 45 degrees,
  // pointing from each hip towards the other leg's side and down (left) or up (right).
  const double yawPitch = s.joints[lHipYawPitch];
  const Vector3d axis = left ? Vector3d(0, 1, -1).normalized() : Vector3d(0, 1, 1).normalized();
  const int roll = left ? lHipRoll : rHipRoll;   // the leg's joints in chain order follow
  return translation({0, left ? d.hipOffsetY : -d.hipOffsetY, -d.hipOffsetZ}) * rotation(yawPitch, axis) *
         rotation(s.joints[roll], Vector3d::UnitX()) * rotation(s.joints[roll + 1], Vector3d::UnitY()) *
         translation({0, 0, -d.thighLength}) * rotation(s.joints[roll + 2], Vector3d::UnitY()) *
         translation({0, 0, -d.tibiaLength}) * rotation(s.joints[roll + 3], Vector3d::UnitY()) *
         rotation(s.joints[roll + 4], Vector3d::UnitX()) * translation({0, 0, -d.footHeight});
}

Isometry3d torsoToGround(const RobotState& s, const NaoDimensions& d, const CameraCalibration& c)
{
  // orientation relative to gravity: ZYX Euler angles with yaw 0
  const Isometry3d tilt = rotation(s.torsoPitch + c.bodyPitch, Vector3d::UnitY()) *
                          rotation(s.torsoRoll + c.bodyRoll, Vector3d::UnitX());
  // height: the supporting sole lies on the ground; with both feet down the lower one does
  const double heightLeft = -(tilt * soleInTorso(s, true, d)).translation().z();
  const double heightRight = -(tilt * soleInTorso(s, false, d)).translation().z();
  const double height = s.support == Support::left    ? heightLeft
                        : s.support == Support::right ? heightRight
                                                      : std::max(heightLeft, heightRight);
  return translation({0, 0, height}) * tilt;
}

Isometry3d cameraInTorso(const RobotState& s, Camera camera, const NaoDimensions& d, const CameraCalibration& c)
{
  const int i = camera == Camera::top ? 0 : 1;
  const Vector3d& offset = camera == Camera::top ? d.topCameraOffset : d.bottomCameraOffset;
  const double tilt = camera == Camera::top ? d.topCameraTilt : d.bottomCameraTilt;
  return translation({0, 0, d.neckOffsetZ}) * rotation(s.joints[headYaw], Vector3d::UnitZ()) *
         rotation(s.joints[headPitch], Vector3d::UnitY()) * translation(offset) *
         rotation(tilt, Vector3d::UnitY()) *
         // calibration about the camera's own axes: yaw, then pitch, then roll
         rotation(c.cameraYaw[i], Vector3d::UnitZ()) * rotation(c.cameraPitch[i], Vector3d::UnitY()) *
         rotation(c.cameraRoll[i], Vector3d::UnitX());
}

Isometry3d cameraToGround(const RobotState& s, Camera camera, const NaoDimensions& d, const CameraCalibration& c)
{
  return torsoToGround(s, d, c) * cameraInTorso(s, camera, d, c);
}
} // namespace eeball::kinematics
