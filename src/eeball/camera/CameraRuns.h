#pragma once
// The two kinds of camera run: a V4L2 device (frames at the driver's pace) and a recorded source
// (a folder or a video, paced at --rate or by the subscriber's acknowledgements). Each publishes
// until the source ends, --count is reached or a stop is requested, prints the summary and
// returns the process's exit code (CameraOptions.h).
#include <lcm/lcm-cpp.hpp>

#include "eeball/camera/CameraConfigSet.h"
#include "eeball/camera/CameraOptions.h"
#include "eeball/camera/CameraStats.h"
#include "eeball/camera/FramePublisher.h"
#include "eeball/camera/StatePose.h"
#include "eeball/kinematics/CameraCalibrationFile.h"

namespace eeball::camera
{
/// statePose: --pose-from-robot-state, else nullptr.
int runDevice(const CameraOptions& a, lcm::LCM& lcm, FramePublisher& pub, CameraStats& stats, CameraConfigSet& configs,
              StatePose* statePose);

/// calibration: the camera offsets for --pose-from-sidecar's robot states.
int runRecorded(const CameraOptions& a, lcm::LCM& lcm, FramePublisher& pub, CameraStats& stats,
                CameraConfigSet& configs, StatePose* statePose, const eeball::kinematics::CameraCalibration& calibration);
} // namespace eeball::camera
