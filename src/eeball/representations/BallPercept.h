#pragma once
// The ball as seen in the current image: at most one per frame (the paper's
// rule: the first accepted candidate ends the search).
#include <Eigen/Core>
#include <cstdint>

#include "eeball/representations/CameraInfo.h"

struct BallPercept
{
  enum class Status : int8_t { seen = 0, noCandidates = 1, allRejected = 2, invalidFrame = 3 };

  bool seen = false;
  Status status = Status::invalidFrame;
  int64_t utime = 0;               ///< of the source image
  int64_t frameId = -1;            ///< of the source image
  CameraId camera = CameraId::top;
  Eigen::Vector2f positionInImage = Eigen::Vector2f::Zero();  ///< ball centre, pixels
  float radiusInImage = 0.f;                                  ///< pixels
  Eigen::Vector2d positionOnField = Eigen::Vector2d::Zero();  ///< robot-relative ground position, metres
  float confidence = 0.f;          ///< of the accepted candidate, else the best one (BallCandidateDecision::confidence)
  int candidates = 0;              ///< produced for this frame
  int candidatesTried = 0;         ///< looked at by the CNN before it stopped
  int earlyExits = 0;              ///< of those, rejected after stage 1
  bool byPrediction = false;       ///< accepted only under the prediction's lowered threshold (BallPrediction)
};
