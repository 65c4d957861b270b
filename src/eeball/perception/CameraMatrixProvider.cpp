#include "eeball/perception/CameraMatrixProvider.h"

#include <cmath>

#include "eeball/framework/DataPaths.h"
#include "eeball/kinematics/CameraCalibrationFile.h"

namespace
{
RejectReason toReason(eeball::kinematics::RobotStateBuffer::Result r)
{
  using R = eeball::kinematics::RobotStateBuffer::Result;
  switch(r)
  {
    case R::ok: return RejectReason::none;
    case R::missing: return RejectReason::stateMissing;
    case R::stale: return RejectReason::stateStale;
    case R::invalid: return RejectReason::stateInvalid;
  }
  return RejectReason::stateInvalid;
}
} // namespace

void CameraMatrixProvider::init()
{
  if(!calibrationFile.empty())
    calibration_ = eeball::kinematics::loadCameraCalibration(eeball::framework::dataPath(calibrationFile));
}

void CameraMatrixProvider::update(CameraMatrix& matrix)
{
  matrix.valid = false;
  matrix.reason = RejectReason::none;
  matrix.detail.clear();
  if(!theImage.valid || !theCameraInfo.valid)
    return;  // the image itself was rejected; ImageStatus says why

  eeball::kinematics::RobotState state;
  const auto result =
      eeball::kinematics::RobotStateBuffer::at(theRobotStates.states, theImage.utime, maxStateAgeUs, state);
  if(result != eeball::kinematics::RobotStateBuffer::Result::ok)
  {
    matrix.reason = toReason(result);
    matrix.detail = std::string(eeball::kinematics::RobotStateBuffer::name(result)) + " at utime " +
                    std::to_string(theImage.utime) + " (" + std::to_string(theRobotStates.states.size()) + " states, newest " +
                    (theRobotStates.states.empty() ? std::string("none")
                                                   : std::to_string(theRobotStates.states.back().utime)) +
                    ")";
    return;
  }
  const auto camera = theImage.camera == CameraId::bottom ? eeball::kinematics::Camera::bottom
                                                          : eeball::kinematics::Camera::top;
  const Eigen::Isometry3d pose = eeball::kinematics::cameraToGround(state, camera, {}, calibration_);
  const Eigen::Vector3d t = pose.translation();
  // finite angles far outside the joint ranges give finite nonsense: not a pose to project with
  if(!pose.matrix().allFinite() || !(t.z() > 0.0) || t.z() > maxCameraHeight)
  {
    matrix.reason = RejectReason::stateInvalid;
    matrix.detail = "robot state at utime " + std::to_string(theImage.utime) + " puts the camera at height " +
                    std::to_string(t.z()) + " m";
    return;
  }
  matrix.cameraToRobot = pose;
  matrix.valid = true;
}

MAKE_MODULE(CameraMatrixProvider)
