#pragma once
// The camera pose of the current image from the robot's own body (the kinematics path): the
// robot state at the image's capture time (the two ROBOT_STATE messages around it, interpolated;
// kinematics::RobotStateBuffer), then kinematics::cameraToGround for the image's camera with the
// robot's calibration (config/robot/calibration.toml). When there is no usable state the pose is
// not guessed: CameraMatrix.valid is false and CameraMatrix.reason says why (state_missing,
// state_stale, state_invalid); the process rejects the frame and counts the reason.
#include <cstdint>
#include <string>

#include "eeball/framework/Module.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "eeball/kinematics/RobotStateBuffer.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/RobotStates.h"

MODULE(CameraMatrixProvider,
  REQUIRES(Image),
  REQUIRES(CameraInfo),
  REQUIRES(RobotStates),
  PROVIDES(CameraMatrix),
  // an image up to this much after the newest state uses the newest one; two states further
  // apart than this are not interpolated (83 Hz: 12 ms apart, so one lost state is tolerated)
  PARAMETER(int, maxStateAgeUs, 30000, 1, 10000000),
  // per-robot camera and body corrections (degrees in the file); "" = none
  PARAMETER(std::string, calibrationFile, "config/robot/calibration.toml"),
  PARAMETER(double, maxCameraHeight, 3.0, 0.01, 100.0));  // metres; a higher or sub-ground pose is invalid

class CameraMatrixProvider : public CameraMatrixProviderBase
{
public:
  const eeball::kinematics::CameraCalibration& calibration() const { return calibration_; }

private:
  void init() override;
  void update(CameraMatrix& matrix) override;

  eeball::kinematics::CameraCalibration calibration_;
};
