#pragma once
// A small ball-chasing state machine on the ball model:
//   search   -- no ball: sweep the head left and right
//   track    -- ball known: follow it with the head until it is stable
//   approach -- walk towards the ball (it is slow enough to reach)
//   stop     -- close enough: stand, keep looking at it
// Every transition has hysteresis so that a noisy model does not flicker.
#include "eeball/framework/Module.h"
#include "eeball/representations/BehaviourInput.h"
#include "eeball/representations/BehaviourStatus.h"

MODULE(BallChaser,
  REQUIRES(BehaviourInput),
  PROVIDES(BehaviourStatus),
  PARAMETER(double, trackSeconds, 0.5, 0.0, 60.0),          // ball known this long before approaching
  PARAMETER(double, maxApproachSpeed, 1.0, 0.0, 20.0),      // m/s: a faster ball is only tracked
  PARAMETER(double, stopDistance, 0.25, 0.05, 5.0),         // m: stop when the ball is this close
  PARAMETER(double, stopHysteresis, 0.10, 0.0, 5.0),        // m: approach again beyond stop + this
  PARAMETER(double, lostGraceSeconds, 0.3, 0.0, 60.0),      // invalid model this long before searching
  PARAMETER(double, sweepAmplitude, 1.5, 0.0, 2.1),         // rad, head yaw of the search sweep
  PARAMETER(double, sweepPeriod, 4.0, 0.5, 60.0),           // s per left-right-left sweep
  PARAMETER(double, searchPitch, 0.35, -0.67, 0.51),        // rad (positive: down)
  PARAMETER(double, cameraHeight, 0.5, 0.1, 1.0),           // m, for the head pitch that centres the ball
  PARAMETER(double, minHeadPitch, -0.67, -1.0, 0.0),        // rad, NAO V6 head pitch range (about -38..+29 deg)
  PARAMETER(double, maxHeadPitch, 0.51, 0.0, 1.0),
  PARAMETER(double, maxHeadYaw, 2.08, 0.0, 2.1));

class BallChaser : public BallChaserBase
{
  void update(BehaviourStatus& status) override;
  void enter(BehaviourStatus& status, BehaviourStatus::State state, int64_t now) const;

  int64_t validSince_ = -1;    ///< when the model last became valid (-1: not valid)
  int64_t invalidSince_ = -1;  ///< when it last became invalid
};
