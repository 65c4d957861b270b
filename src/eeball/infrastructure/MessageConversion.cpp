#include "eeball/infrastructure/MessageConversion.h"

#include <algorithm>

namespace eeball::infrastructure
{
spl::ball_percept_t toMessage(const BallPercept& p)
{
  spl::ball_percept_t m{};
  m.utime = p.utime;
  m.frame_id = p.frameId;
  m.camera = static_cast<int8_t>(p.camera);
  m.seen = p.seen;
  m.status = static_cast<int8_t>(p.status);
  m.center_x = p.positionInImage.x();
  m.center_y = p.positionInImage.y();
  m.radius_px = p.radiusInImage;
  m.position_x = p.positionOnField.x();
  m.position_y = p.positionOnField.y();
  m.confidence = p.confidence;
  m.candidates = static_cast<int16_t>(p.candidates);
  m.candidates_tried = static_cast<int16_t>(p.candidatesTried);
  m.early_exits = static_cast<int16_t>(p.earlyExits);
  return m;
}

BallPercept fromMessage(const spl::ball_percept_t& m)
{
  BallPercept p;
  p.utime = m.utime;
  p.frameId = m.frame_id;
  p.camera = m.camera == 1 ? CameraId::bottom : CameraId::top;
  p.seen = m.seen;
  p.status = static_cast<BallPercept::Status>(m.status);
  p.positionInImage = {m.center_x, m.center_y};
  p.radiusInImage = m.radius_px;
  p.positionOnField = {m.position_x, m.position_y};
  p.confidence = m.confidence;
  p.candidates = m.candidates;
  p.candidatesTried = m.candidates_tried;
  p.earlyExits = m.early_exits;
  return p;
}

spl::ball_model_t toMessage(const BallModel& b)
{
  spl::ball_model_t m{};
  m.utime = b.utime;
  m.frame_id = b.frameId;
  m.camera = static_cast<int8_t>(b.camera);
  m.valid = b.valid;
  m.lost = b.lost;
  m.position[0] = b.position.x();
  m.position[1] = b.position.y();
  m.velocity[0] = b.velocity.x();
  m.velocity[1] = b.velocity.y();
  for(int r = 0; r < 4; ++r)
    for(int c = 0; c < 4; ++c)
      m.covariance[4 * r + c] = b.covariance(r, c);
  m.last_seen_utime = b.lastSeenUtime;
  m.percepts_accepted = b.perceptsAccepted;
  m.percepts_rejected = b.perceptsRejected;
  return m;
}

BallModel fromMessage(const spl::ball_model_t& m)
{
  BallModel b;
  b.utime = m.utime;
  b.frameId = m.frame_id;
  b.camera = m.camera == 1 ? CameraId::bottom : CameraId::top;
  b.valid = m.valid;
  b.lost = m.lost;
  b.position = {m.position[0], m.position[1]};
  b.velocity = {m.velocity[0], m.velocity[1]};
  for(int r = 0; r < 4; ++r)
    for(int c = 0; c < 4; ++c)
      b.covariance(r, c) = m.covariance[4 * r + c];
  b.lastSeenUtime = m.last_seen_utime;
  b.perceptsAccepted = m.percepts_accepted;
  b.perceptsRejected = m.percepts_rejected;
  return b;
}

spl::behaviour_status_t toMessage(const BehaviourStatus& s)
{
  spl::behaviour_status_t m{};
  m.utime = s.utime;
  m.frame_id = s.frameId;
  m.state = static_cast<int8_t>(s.state);
  m.state_name = stateName(s.state);
  m.head_yaw = s.headYaw;
  m.head_pitch = s.headPitch;
  m.walk_x = s.walkX;
  m.walk_y = s.walkY;
  m.walk_theta = s.walkTheta;
  m.ball_distance = s.ballDistance;
  return m;
}

spl::ball_candidates_t toMessage(const BallPercept& frame, const BallCandidates& candidates, const BallPatches& patches,
                                 const BallCandidateDecisions& decisions)
{
  spl::ball_candidates_t m{};
  m.utime = frame.utime;
  m.frame_id = frame.frameId;
  m.camera = static_cast<int8_t>(frame.camera);
  const std::size_t n = std::min<std::size_t>(candidates.candidates.size(), 32767);
  m.candidates.resize(n);
  for(std::size_t i = 0; i < n; ++i)
  {
    const BallCandidate& c = candidates.candidates[i];
    spl::ball_candidate_t& out = m.candidates[i];
    out.center_x = c.x;
    out.center_y = c.y;
    out.expected_radius = c.radius;
    out.score = c.score;
    if(i < patches.patches.size())
    {
      out.box_x = patches.patches[i].originX;
      out.box_y = patches.patches[i].originY;
      out.box_size = patches.patches[i].size;
    }
    out.exit_confidence = -1.f;
    out.confidence = -1.f;
    out.decision = spl::ball_candidate_t::DECISION_NOT_RUN;
    if(i < decisions.decisions.size())
    {
      out.exit_confidence = decisions.decisions[i].exitConfidence;
      out.confidence = decisions.decisions[i].confidence;
      out.decision = static_cast<int8_t>(decisions.decisions[i].decision);
    }
  }
  m.count = static_cast<int16_t>(n);
  return m;
}
} // namespace eeball::infrastructure
