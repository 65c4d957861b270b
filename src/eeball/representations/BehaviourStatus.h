#pragma once
// What the behaviour decided: its state and the head and walk targets.
#include <cstdint>

struct BehaviourStatus
{
  enum class State : int8_t { search = 0, track = 1, approach = 2, stop = 3 };
  State state = State::search;
  int64_t utime = 0;
  int64_t frameId = -1;
  int64_t stateSinceUtime = 0;
  double headYaw = 0.0;    ///< radians
  double headPitch = 0.0;
  double walkX = 0.0;      ///< robot-relative walk target (m, m, rad)
  double walkY = 0.0;
  double walkTheta = 0.0;
  double ballDistance = -1.0;  ///< metres, negative when unknown
};

inline const char* stateName(BehaviourStatus::State s)
{
  switch(s)
  {
    case BehaviourStatus::State::search: return "search";
    case BehaviourStatus::State::track: return "track";
    case BehaviourStatus::State::approach: return "approach";
    case BehaviourStatus::State::stop: return "stop";
  }
  return "unknown";
}
