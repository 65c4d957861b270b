// BallChaser transitions on constructed ball models, with the shipped behaviour config.
#include <cmath>
#include <map>
#include <string>

#include "../common/Check.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/representations/BehaviourInput.h"
#include "eeball/representations/BehaviourStatus.h"

namespace
{
using State = BehaviourStatus::State;

struct Chaser
{
  eeball::framework::ModuleManager mm{std::string(EEBALL_SOURCE_DIR) + "/config/behaviour.modules.toml", {"BehaviourInput"}};
  const BehaviourStatus& status = mm.blackboard().get<BehaviourStatus>("BehaviourStatus");

  State step(int64_t t, bool valid, Eigen::Vector2d pos = Eigen::Vector2d::Zero(),
             Eigen::Vector2d vel = Eigen::Vector2d::Zero(), bool lost = false)
  {
    BehaviourInput& in = mm.blackboard().get<BehaviourInput>("BehaviourInput");
    in.now = t;
    in.ballModel = BallModel{};
    in.ballModel.valid = valid;
    in.ballModel.lost = lost;
    in.ballModel.position = pos;
    in.ballModel.velocity = vel;
    mm.runFrame();
    return status.state;
  }
};

void testSearchSweeps()
{
  Chaser c;
  double minYaw = 10, maxYaw = -10;
  for(int64_t t = 0; t < 4000000; t += 100000)
  {
    CHECK(c.step(t, false) == State::search);
    minYaw = std::min(minYaw, c.status.headYaw);
    maxYaw = std::max(maxYaw, c.status.headYaw);
    CHECK(c.status.walkX == 0.0 && c.status.ballDistance < 0);
  }
  CHECK(maxYaw > 1.2 && minYaw < -1.2 && maxYaw <= 1.5 + 1e-9);
}

void testTrackThenApproachThenStop()
{
  Chaser c;
  const Eigen::Vector2d ball(2.0, 1.0);
  CHECK(c.step(0, true, ball) == State::track);
  CHECK_NEAR(c.status.headYaw, std::atan2(1.0, 2.0), 1e-9);
  CHECK(c.step(400000, true, ball) == State::track);   // not yet 0.5 s
  CHECK(c.step(600000, true, ball) == State::approach);
  CHECK(c.status.walkX > 0 && c.status.walkY > 0);
  CHECK_NEAR(c.status.walkTheta, std::atan2(1.0, 2.0), 1e-9);
  CHECK_NEAR(std::hypot(c.status.walkX, c.status.walkY), ball.norm() - 0.25, 1e-9);
  CHECK(c.step(700000, true, Eigen::Vector2d(0.2, 0.0)) == State::stop);
  CHECK(c.step(800000, true, Eigen::Vector2d(0.3, 0.0)) == State::stop);      // within the hysteresis
  CHECK(c.step(900000, true, Eigen::Vector2d(0.4, 0.0)) == State::approach);  // beyond 0.25 + 0.10
}

void testFastBallIsOnlyTracked()
{
  Chaser c;
  const Eigen::Vector2d fast(-2.0, 0.0);
  for(int64_t t = 0; t <= 2000000; t += 100000)
    CHECK(c.step(t, true, Eigen::Vector2d(3.0 - 2.0 * t * 1e-6, 0.5), fast) == State::track);
  CHECK(c.step(2100000, true, Eigen::Vector2d(1.0, 0.5), Eigen::Vector2d(-0.2, 0)) == State::approach);
}

void testLostBallSearchesAgain()
{
  Chaser c;
  c.step(0, true, Eigen::Vector2d(1.0, 0.0));
  CHECK(c.step(1000000, true, Eigen::Vector2d(1.0, 0.0)) == State::approach);
  CHECK(c.step(1100000, false) == State::approach);  // a short gap is tolerated
  CHECK(c.step(1500000, false) == State::search);    // beyond the 0.3 s grace
  c.step(1600000, true, Eigen::Vector2d(1.0, 0.0));
  CHECK(c.status.state == State::track);
  CHECK(c.step(1650000, false, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), true) == State::search);  // lost: at once
}
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"search", testSearchSweeps}, {"approach", testTrackThenApproachThenStop}, {"fast_ball", testFastBallIsOnlyTracked},
      {"lost", testLostBallSearchesAgain}};
  return testing_support::runCases(argc, argv, cases);
}
