#pragma once
// Representations <-> LCM messages, in one place for every process.
#include "eeball/representations/BallCandidateDecisions.h"
#include "eeball/representations/BallCandidates.h"
#include "eeball/representations/BallModel.h"
#include "eeball/representations/BallPatches.h"
#include "eeball/representations/BallPercept.h"
#include "eeball/representations/BehaviourStatus.h"
#include "spl/ball_candidates_t.hpp"
#include "spl/ball_model_t.hpp"
#include "spl/ball_percept_t.hpp"
#include "spl/behaviour_status_t.hpp"

namespace eeball::infrastructure
{
spl::ball_percept_t toMessage(const BallPercept& p);
BallPercept fromMessage(const spl::ball_percept_t& m);
spl::ball_model_t toMessage(const BallModel& b);
BallModel fromMessage(const spl::ball_model_t& m);
spl::behaviour_status_t toMessage(const BehaviourStatus& s);
/// The debug record of one frame: every candidate, its patch box and the detector's decision.
spl::ball_candidates_t toMessage(const BallPercept& frame, const BallCandidates& candidates, const BallPatches& patches,
                                 const BallCandidateDecisions& decisions);

/// Decodes an LCM message of fixed size (no variable arrays); false when it is not one.
template<typename T> bool decodeFixed(const void* data, std::size_t size, T& out)
{
  return size <= (1u << 20) && out.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}
} // namespace eeball::infrastructure
