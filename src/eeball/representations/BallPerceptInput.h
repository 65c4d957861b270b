#pragma once
// A ball percept as the localization process receives it (decoded
// ball_percept_t), plus the tick time. Written by the process before each update.
#include <cstdint>

#include "eeball/representations/BallPercept.h"

struct BallPerceptInput
{
  int64_t now = 0;            ///< time of this update, µs (the percept's utime, or the tick's)
  bool hasPercept = false;    ///< false on a timer tick without a new percept
  BallPercept percept;
};
