#pragma once
// Where the ball is expected in the current image: the ball model propagated to the image's capture
// time and projected with that image's camera matrix (BallPredictionProvider). BallCandidateProvider
// puts a candidate at it first; EarlyExitBallDetector may accept a candidate inside its uncertainty at a
// lower threshold, as far as `weight` allows.
#include <cstdint>

struct BallPrediction
{
  bool valid = false;    ///< false: no confirmed model, the ball outside this image, or too old
  float x = 0.f;         ///< predicted ball centre in the image, px (continuous; pixel i covers [i, i+1))
  float y = 0.f;
  float radius = 0.f;    ///< predicted radius in the image, px; <= 0: use the expected radius at (x, y)
  float sigma = 0.f;     ///< image-space uncertainty of the centre: 1 std along its longest axis, px
  float gate = 0.f;      ///< px: a candidate (and the network's ball centre) this close to (x, y) is inside
  float weight = 0.f;    ///< 0..1: how far the detector may lower its threshold inside the gate (0: a box only)
  float distance = 0.f;  ///< predicted ball distance on the ground, m
  int64_t ageUs = 0;     ///< since the model's last percept
};
