// BallModelProvider on synthetic tracks, with the shipped localization config.
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "../common/Check.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/representations/BallModel.h"
#include "eeball/representations/BallPerceptInput.h"

namespace
{
struct Filter
{
  eeball::framework::ModuleManager mm{std::string(EEBALL_SOURCE_DIR) + "/config/localization.modules.toml", {"BallPerceptInput"}};
  const BallModel& model = mm.blackboard().get<BallModel>("BallModel");

  void percept(int64_t t, Eigen::Vector2d pos, bool seen = true)
  {
    BallPerceptInput& in = mm.blackboard().get<BallPerceptInput>("BallPerceptInput");
    in.now = t;
    in.hasPercept = true;
    in.percept = BallPercept{};
    in.percept.seen = seen;
    in.percept.utime = t;
    in.percept.positionOnField = pos;
    mm.runFrame();
  }
  void tick(int64_t t)
  {
    BallPerceptInput& in = mm.blackboard().get<BallPerceptInput>("BallPerceptInput");
    in.now = t;
    in.hasPercept = false;
    mm.runFrame();
  }
};

constexpr int64_t kFrame = 33333;  // 30 Hz

Eigen::Vector2d truth(double t) { return Eigen::Vector2d(2.5, 0.6) + t * Eigen::Vector2d(-0.8, -0.2); }

void testRollingBall()
{
  Filter f;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  double posErr = 0, velErr = 0;
  int n = 0;
  for(int i = 0; i < 75; ++i)  // 2.5 s rolling towards the robot
  {
    const double t = i * kFrame * 1e-6;
    const Eigen::Vector2d p = truth(t);
    const double sigma = 0.02 + 0.04 * p.norm();  // the percept noise the filter is configured for
    f.percept(1000000 + i * kFrame, p + sigma * Eigen::Vector2d(noise(rng), noise(rng)));
    if(t >= 1.0)  // after one second of convergence
    {
      posErr += (f.model.position - p).norm();
      velErr += (f.model.velocity - Eigen::Vector2d(-0.8, -0.2)).norm();
      ++n;
    }
  }
  posErr /= n;
  velErr /= n;
  std::printf("rolling ball: mean position error %.3f m, mean velocity error %.3f m/s over %d frames\n", posErr, velErr, n);
  CHECK(f.model.valid && !f.model.lost);
  CHECK(posErr < 0.06);  // the stated tracking error: under 6 cm with 2-12 cm percept noise
  CHECK(velErr < 0.25);
  CHECK(f.model.perceptsAccepted == 75);
}

void testOutlierRejected()
{
  Filter f;
  for(int i = 0; i < 30; ++i)
    f.percept(i * kFrame, truth(i * kFrame * 1e-6));
  const int rejectedBefore = f.model.perceptsRejected;
  f.percept(30 * kFrame, Eigen::Vector2d(-1.0, 2.0));  // a false positive far away
  CHECK(f.model.perceptsRejected == rejectedBefore + 1);
  CHECK((f.model.position - truth(30 * kFrame * 1e-6)).norm() < 0.05);
  f.percept(31 * kFrame, truth(31 * kFrame * 1e-6));
  CHECK(f.model.perceptsRejected == rejectedBefore + 1);
}

void testTeleportRestartsTrack()
{
  Filter f;
  for(int i = 0; i < 30; ++i)
    f.percept(i * kFrame, Eigen::Vector2d(1.0, 0.0));
  for(int i = 30; i < 34; ++i)  // kicked away: every percept now says (3, -1)
    f.percept(i * kFrame, Eigen::Vector2d(3.0, -1.0));
  CHECK((f.model.position - Eigen::Vector2d(3.0, -1.0)).norm() < 0.1);
}

void testTimeout()
{
  Filter f;
  for(int i = 0; i < 10; ++i)
    f.percept(i * kFrame, Eigen::Vector2d(1.5, 0.0));
  const int64_t last = 9 * kFrame;
  double trace = f.model.covariance.trace();
  bool grew = true;
  f.percept(last + kFrame, Eigen::Vector2d::Zero(), false);  // "not seen" percepts do not update
  CHECK(f.model.valid && (f.model.position - Eigen::Vector2d(1.5, 0.0)).norm() < 0.05);
  for(int64_t t = last + 100000; t < last + 1900000; t += 100000)
  {
    f.tick(t);
    CHECK(f.model.valid && !f.model.lost);
    grew = grew && f.model.covariance.trace() > trace;
    trace = f.model.covariance.trace();
  }
  CHECK(grew);
  f.tick(last + 2100000);  // past the 2 s timeout of the config
  CHECK(!f.model.valid && f.model.lost);
  f.percept(last + 2200000, Eigen::Vector2d(0.8, 0.3));  // found again: a fresh track
  CHECK(f.model.valid && !f.model.lost);
  CHECK((f.model.position - Eigen::Vector2d(0.8, 0.3)).norm() < 1e-9);
}
} // namespace

int main(int argc, char** argv)
{
  const std::map<std::string, void (*)()> cases = {
      {"rolling", testRollingBall}, {"outlier", testOutlierRejected}, {"teleport", testTeleportRestartsTrack},
      {"timeout", testTimeout}};
  if(argc != 2 || !cases.count(argv[1]))
    return 2;
  cases.at(argv[1])();
  return testing_support::finish(argv[1]);
}
