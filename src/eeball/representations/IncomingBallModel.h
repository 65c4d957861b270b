#pragma once
// The ball model as the perception process receives it (BALL_MODEL from the localization process,
// decoded; in the in-process tools the model of the same process), and the accepts of this process
// that did not lean on a prediction. Written by the process (not a module) before each frame, like
// IncomingImage; BallPredictionProvider reads it.
#include <array>
#include <cstdint>

#include "eeball/representations/BallModel.h"
#include "eeball/representations/BallPercept.h"

/// The process's own accepts made at the detector's plain threshold (both cameras): only these confirm a
/// model for the lowered threshold, so that an accept that needed the prediction cannot keep it alive.
struct BallEvidence
{
  static constexpr int kKept = 8;
  std::array<int64_t, kKept> utimes{};  ///< the newest independent accepts (ring; 0: empty slot)
  int next = 0;
  int64_t independent = 0;              ///< counted since the start
  int64_t byPrediction = 0;             ///< accepts that needed the prediction's threshold

  void note(const BallPercept& p)
  {
    if(!p.seen)
      return;
    if(p.byPrediction)
    {
      ++byPrediction;
      return;
    }
    utimes[static_cast<std::size_t>(next)] = p.utime;
    next = (next + 1) % kKept;
    ++independent;
  }
  /// newest independent accept at or before t (0: none)
  int64_t newestAtOrBefore(int64_t t) const
  {
    int64_t best = 0;
    for(int64_t u : utimes)
      if(u > best && u <= t)
        best = u;
    return best;
  }
  /// independent accepts in [from, to]
  int countIn(int64_t from, int64_t to) const
  {
    int n = 0;
    for(int64_t u : utimes)
      n += u != 0 && u >= from && u <= to;
    return n;
  }
};

struct IncomingBallModel
{
  BallModel model;            ///< model.valid false: none received yet, or the model has no ball
  bool received = false;      ///< a model has arrived at all
  int64_t messages = 0;       ///< BALL_MODEL messages decoded
  int64_t rejected = 0;       ///< undecodable ones
  BallEvidence evidence;
};
