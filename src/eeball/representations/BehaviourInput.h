#pragma once
// The ball model as the behaviour process receives it, and the time of this decision.
#include <cstdint>

#include "eeball/representations/BallModel.h"

struct BehaviourInput
{
  int64_t now = 0;  ///< µs
  BallModel ballModel;
};
