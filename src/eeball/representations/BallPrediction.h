#pragma once
// Where the ball is expected in the current image, from the previous frame's
// percept or the ball model. Provided by whoever tracks the ball (not by the
// candidate stage); BallCandidateProvider USES it to seed the candidate list.
struct BallPrediction
{
  bool valid = false;    ///< false: no prediction for this camera and frame
  float x = 0.f;         ///< predicted ball centre in the image, px (continuous; pixel i covers [i, i+1))
  float y = 0.f;
  float radius = 0.f;    ///< predicted radius in the image, px; <= 0: use the expected radius at (x, y)
};
