#include "eeball/behaviour/BallChaser.h"

#include <algorithm>
#include <cmath>

void BallChaser::enter(BehaviourStatus& status, BehaviourStatus::State state, int64_t now) const
{
  if(status.state != state)
  {
    status.state = state;
    status.stateSinceUtime = now;
  }
}

void BallChaser::update(BehaviourStatus& status)
{
  using State = BehaviourStatus::State;
  const int64_t now = theBehaviourInput.now;
  const BallModel& ball = theBehaviourInput.ballModel;
  status.utime = now;
  status.frameId = ball.frameId;

  if(ball.valid)
  {
    invalidSince_ = -1;
    if(validSince_ < 0)
      validSince_ = now;
  }
  else
  {
    validSince_ = -1;
    if(invalidSince_ < 0)
      invalidSince_ = now;
  }
  const double seconds = 1e-6;
  const double distance = ball.valid ? ball.position.norm() : -1.0;
  const double speed = ball.velocity.norm();

  switch(status.state)
  {
    case State::search:
      if(ball.valid)
        enter(status, State::track, now);
      break;
    case State::track:
    case State::approach:
    case State::stop:
      if(!ball.valid)
      {
        if(ball.lost || seconds * static_cast<double>(now - invalidSince_) >= lostGraceSeconds)
          enter(status, State::search, now);
        break;
      }
      if(status.state == State::track)
      {
        if(distance < stopDistance)
          enter(status, State::stop, now);
        else if(seconds * static_cast<double>(now - validSince_) >= trackSeconds && speed <= maxApproachSpeed)
          enter(status, State::approach, now);
      }
      else if(status.state == State::approach)
      {
        if(distance < stopDistance)
          enter(status, State::stop, now);
        else if(speed > maxApproachSpeed * 1.2)
          enter(status, State::track, now);
      }
      else if(distance > stopDistance + stopHysteresis)
        enter(status, State::approach, now);
      break;
  }

  status.ballDistance = distance;
  status.walkX = status.walkY = status.walkTheta = 0.0;
  if(status.state == State::search)
  {
    const double phase = 2.0 * M_PI * seconds * static_cast<double>(now - status.stateSinceUtime) / sweepPeriod;
    status.headYaw = sweepAmplitude * std::sin(phase);
    status.headPitch = searchPitch;
    return;
  }
  if(!ball.valid)
    return;  // grace period: hold the head where it was
  status.headYaw = std::clamp(std::atan2(ball.position.y(), ball.position.x()), -maxHeadYaw, maxHeadYaw);
  status.headPitch = std::clamp(std::atan2(cameraHeight - 0.05, std::max(distance, 1e-3)), minHeadPitch, maxHeadPitch);
  if(status.state == State::approach)
  {
    const double heading = std::atan2(ball.position.y(), ball.position.x());
    const double remaining = std::max(0.0, distance - stopDistance);
    status.walkX = remaining * std::cos(heading);
    status.walkY = remaining * std::sin(heading);
    status.walkTheta = heading;
  }
}

MAKE_MODULE(BallChaser)
