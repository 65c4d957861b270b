#include "eeball/camera/CameraStats.h"

#include <cstdio>

namespace eeball::camera
{
namespace
{
/// printf into a string; only numbers go through it (every text is appended as a string), so the
/// buffer is always large enough
std::string format(const char* fmt, auto... args)
{
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}
} // namespace

std::string summaryLine(const CameraOptions& a, const CameraStats& s, const V4l2Source::Counters* dev)
{
  int64_t rejects = 0;
  std::string reasons;
  for(const auto& [r, n] : s.stateRejects)
  {
    rejects += n;
    reasons += " " + r + "=" + std::to_string(n);
  }
  std::string line = format("camera: published %lld frames (top %lld, bottom %lld), skipped %lld unreadable",
                            (long long)s.total(), (long long)s.published[0], (long long)s.published[1],
                            (long long)s.skipped);
  if(a.poseFromSidecar)
    line += format(", %lld without a sidecar pose", (long long)s.noSidecarPose);
  if(a.poseFromState)
    line += format(", %lld dropped without a robot state (", (long long)rejects) + reasons + " )";
  if(a.fast)
    line += format(", %lld unacknowledged", (long long)s.unacknowledged);
  if(dev)
    line += format("; device: %lld stalls, %lld losses, %lld corrupt, %lld reopens (%lld failed attempts)",
                   (long long)dev->stalls, (long long)dev->losses, (long long)dev->corrupt, (long long)dev->reopens,
                   (long long)dev->reopenFailures);
  return line;
}

std::string summaryJson(const CameraStats& s, const V4l2Source::Counters* dev)
{
  std::string reasonsJson;
  for(const auto& [r, n] : s.stateRejects)
    reasonsJson += std::string(reasonsJson.empty() ? "" : ", ") + "\"" + r + "\": " + std::to_string(n);
  std::string json =
      format("{\"published\": %lld, \"published_top\": %lld, \"published_bottom\": %lld, \"skipped\": %lld, "
             "\"other_camera\": %lld, \"no_sidecar_pose\": %lld, \"state_rejects\": {",
             (long long)s.total(), (long long)s.published[0], (long long)s.published[1], (long long)s.skipped,
             (long long)s.otherCamera, (long long)s.noSidecarPose) +
      reasonsJson +
      format("}, \"robot_states\": %lld, \"robot_states_rejected\": %lld, \"unacknowledged\": %lld, \"loops\": %lld",
             (long long)s.robotStates, (long long)s.robotStatesRejected, (long long)s.unacknowledged, (long long)s.loops);
  if(dev)
    json += format(", \"device\": {\"frames\": %lld, \"stalls\": %lld, \"losses\": %lld, \"corrupt\": %lld, "
                   "\"reopens\": %lld, \"reopen_failures\": %lld}",
                   (long long)dev->frames, (long long)dev->stalls, (long long)dev->losses, (long long)dev->corrupt,
                   (long long)dev->reopens, (long long)dev->reopenFailures);
  return json + "}";
}

void printSummary(const CameraOptions& a, const CameraStats& s, const V4l2Source::Counters* dev)
{
  if(!a.quiet)
    std::fprintf(stderr, "%s\n", summaryLine(a, s, dev).c_str());
  if(a.json)
  {
    std::printf("%s\n", summaryJson(s, dev).c_str());
    std::fflush(stdout);
  }
}
} // namespace eeball::camera
