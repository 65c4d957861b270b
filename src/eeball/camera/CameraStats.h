#pragma once
// What a camera run counts, and its summary: a line on stderr and the --json line on stdout.
#include <cstdint>
#include <map>
#include <string>

#include "eeball/camera/CameraOptions.h"
#include "eeball/camera/V4l2Capture.h"

namespace eeball::camera
{
struct CameraStats
{
  int64_t published[2] = {0, 0};
  int64_t skipped = 0;          ///< unreadable frames (folder, video)
  int64_t otherCamera = 0;      ///< folder frames of the other camera (--camera)
  int64_t noSidecarPose = 0;    ///< --pose-from-sidecar without a pose in the sidecar
  std::map<std::string, int64_t> stateRejects;  ///< --pose-from-robot-state: state_missing, ...
  int64_t unacknowledged = 0;   ///< --as-fast-as-possible: no ack within the timeout
  int64_t loops = 0;
  int64_t robotStates = 0, robotStatesRejected = 0;
  int64_t total() const { return published[0] + published[1]; }
};

/// The human-readable summary (one line, no newline); the counts an option does not use are left out.
std::string summaryLine(const CameraOptions& a, const CameraStats& s, const V4l2Source::Counters* dev);
/// The --json summary (one JSON object, no newline); "device" only for a device run.
std::string summaryJson(const CameraStats& s, const V4l2Source::Counters* dev);
/// Both, as the options ask (--quiet: no line on stderr; --json: the JSON line on stdout).
void printSummary(const CameraOptions& a, const CameraStats& s, const V4l2Source::Counters* dev);
} // namespace eeball::camera
