#include "eeball/infrastructure/TimingPublisher.h"

#include <cmath>

#include "eeball/framework/Stopwatch.h"

namespace eeball::infrastructure
{
spl::timing_t makeTiming(const std::string& process, int64_t frameId, CameraId camera, const FrameTiming& timing,
                         const PerceptionCounters& counters, const FrameWork& work)
{
  spl::timing_t t;
  t.utime = eeball::framework::wallMicros();
  t.frame_id = frameId;
  t.camera = static_cast<int8_t>(camera);
  t.process = process;
  t.num_modules = static_cast<int16_t>(timing.moduleNames.size());
  t.module_names = timing.moduleNames;
  t.module_us.resize(timing.moduleMicros.size());
  for(std::size_t i = 0; i < timing.moduleMicros.size(); ++i)
    t.module_us[i] = static_cast<int32_t>(std::lround(timing.moduleMicros[i]));
  t.total_us = static_cast<int32_t>(std::lround(timing.totalMicros));
  t.frames_received = counters.framesReceived;
  t.frames_processed = counters.framesProcessed;
  t.frames_dropped = counters.framesDropped;
  t.frame_id_jumps = counters.frameIdJumps;
  t.messages_rejected = counters.totalRejected();
  for(std::size_t r = 1; r < counters.rejected.size(); ++r)
  {
    t.reject_reasons.push_back(rejectReasonName(static_cast<RejectReason>(r)));
    t.reject_counts.push_back(counters.rejected[r]);
  }
  t.reject_reasons.push_back("module_error");
  t.reject_counts.push_back(counters.moduleErrors);
  t.num_reject_reasons = static_cast<int16_t>(t.reject_reasons.size());
  t.candidates = static_cast<int16_t>(work.candidates);
  t.early_exits = static_cast<int16_t>(work.earlyExits);
  t.full_runs = static_cast<int16_t>(work.fullRuns);
  t.receive_to_publish_us = work.receiveToPublishUs;
  t.robot_states_received = counters.robotStatesReceived;
  t.robot_states_rejected = counters.robotStatesRejected;
  return t;
}
} // namespace eeball::infrastructure
