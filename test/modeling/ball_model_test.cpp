// BallModelProvider on synthetic tracks, with the shipped localization config; the
// localization process's ROBOT_STATE decoding and odometry history.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "../common/Check.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/processes/RobotOdometryInput.h"
#include "eeball/representations/BallModel.h"
#include "eeball/representations/BallPerceptInput.h"
#include "eeball/representations/RobotOdometry.h"

namespace
{
const std::string kConfig = std::string(EEBALL_SOURCE_DIR) + "/config/localization.modules.toml";

/// The shipped config with some BallModelProvider parameters replaced.
toml::table localizationConfig(const std::vector<std::pair<std::string, double>>& overrides)
{
  toml::table config = eeball::framework::parseConfigFile(kConfig);
  toml::table* parameters = config["parameters"]["BallModelProvider"].as_table();
  for(const auto& [key, value] : overrides)
    parameters->insert_or_assign(key, value);

  return config;
}

struct Filter
{
  explicit Filter(const std::vector<std::pair<std::string, double>>& overrides = {})
    : mm(kConfig, localizationConfig(overrides), {"BallPerceptInput", "RobotOdometry"})
  {
  }
  eeball::framework::ModuleManager mm;
  const BallModel& model = mm.blackboard().get<BallModel>("BallModel");
  /// What the process writes before each update (invalid: no robot states).
  RobotOdometry& odometry() { return mm.blackboard().get<RobotOdometry>("RobotOdometry"); }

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
// ---------------------------------------------------------------------------
// Odometry and friction (docs/ball-model.md). A scenario drives the filter the way the
// localization process does: robot states at 100 Hz into the odometry history (encoded as
// robot_state_t and decoded by the process's own function), percepts at 30 Hz that arrive
// `latency` after their capture time with the odometry interpolated to that time, and, once
// the percepts stop, the process's 100 ms ticks.
// ---------------------------------------------------------------------------
struct Pose
{
  double x = 0, y = 0, rotation = 0;
};

std::vector<uint8_t> encodeRobotState(int64_t utime, int64_t seq, const Pose& pose)
{
  spl::robot_state_t m{};
  m.utime = utime;
  m.seq = seq;
  m.support_foot = spl::robot_state_t::SUPPORT_BOTH;
  m.accelerometer[2] = 9.81f;
  // written as bytes: lcm-gen's encoder reads doubles through an int64_t* (strict aliasing)
  std::memcpy(&m.odometry_x, &pose.x, sizeof(double));
  std::memcpy(&m.odometry_y, &pose.y, sizeof(double));
  std::memcpy(&m.odometry_rotation, &pose.rotation, sizeof(double));
  std::vector<uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

Eigen::Vector2d relative(const Pose& robot, const Eigen::Vector2d& ballInOdometry)
{
  return Eigen::Rotation2Dd(-robot.rotation) * (ballInOdometry - Eigen::Vector2d(robot.x, robot.y));
}

struct Scenario
{
  std::function<Pose(double)> robot;                  ///< robot pose in the odometry frame at t (s)
  std::function<Eigen::Vector2d(double)> ball;        ///< ball in the odometry frame at t
  double perceptsUntil = 2.0;                         ///< s: the last capture time with a percept
  double runUntil = 3.0;                              ///< s
  bool robotStates = true;                            ///< publish ROBOT_STATE at all
  double noiseBase = 0.0, noisePerMeter = 0.0;        ///< percept noise std (m)
  unsigned seed = 1;
  double latency = 0.05;                              ///< s from capture to the percept's arrival
  /// called after every update of the model: time (s), the true relative ball position
  std::function<void(double, const Eigen::Vector2d&)> observe;
};

constexpr int64_t kStart = 1000000;  // µs, utime of t = 0

void run(Filter& f, const Scenario& s)
{
  eeball::processes::OdometryHistory history;
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  int64_t seq = 0;
  int frame = 0;
  int64_t nextTick = -1;
  const int64_t endUs = static_cast<int64_t>(std::llround(s.runUntil * 1e6));
  for(int64_t us = 0; us <= endUs; us += 1000)
  {
    if(s.robotStates && us % 10000 == 0)
    {
      const std::vector<uint8_t> bytes = encodeRobotState(kStart + us, seq++, s.robot(us * 1e-6));
      eeball::processes::OdometrySample sample;
      CHECK(eeball::processes::decodeRobotOdometry(bytes.data(), bytes.size(), sample) ==
            eeball::processes::RobotStateResult::ok);
      history.push(sample);
    }
    const int64_t capture = frame * kFrame;
    if(capture <= static_cast<int64_t>(s.perceptsUntil * 1e6) && capture + s.latency * 1e6 <= us)
    {
      const double t = capture * 1e-6;
      const Eigen::Vector2d truthRelative = relative(s.robot(t), s.ball(t));
      const double sigma = s.noiseBase + s.noisePerMeter * truthRelative.norm();
      f.odometry() = history.at(std::max(kStart + capture, f.model.utime));
      f.percept(kStart + capture, truthRelative + sigma * Eigen::Vector2d(noise(rng), noise(rng)));
      if(s.observe)
        s.observe(t, truthRelative);
      ++frame;
      nextTick = us + 100000;
    }
    else if(nextTick >= 0 && (us >= nextTick || us == endUs))  // no percept for 100 ms: the process's tick
    {                                                            // (and one at the end, to check there)
      const double t = us * 1e-6;
      f.odometry() = history.at(std::max(kStart + us, f.model.utime));
      f.tick(kStart + us);
      if(s.observe)
        s.observe(t, relative(s.robot(t), s.ball(t)));
      nextTick = us + 100000;
    }
  }
}

/// A robot walking straight at 0.25 m/s towards a ball that lies at (2.0, 0.3) in the
/// odometry frame; percepts for 2 s, then 1 s without (the ball left the view).
/// By hand: at t the ball is at (2.0 - 0.25 t, 0.3) relative, its ground velocity is 0; after
/// 3 s the robot walked 0.75 m: (1.25, 0.3).
void testWalkTowardsStaticBall()
{
  const Eigen::Vector2d ball(2.0, 0.3);
  auto scenario = [&](bool odometry, unsigned seed) {
    Scenario s;
    s.robot = [](double t) { return Pose{0.25 * t, 0.0, 0.0}; };
    s.ball = [&](double) { return ball; };
    s.perceptsUntil = 2.0;
    s.runUntil = 3.0;
    s.robotStates = odometry;
    s.noiseBase = 0.01;
    s.noisePerMeter = 0.02;
    s.seed = seed;
    return s;
  };
  const Eigen::Vector2d expected(2.0 - 0.25 * 3.0, 0.3);  // walked 0.75 m
  const int seeds = 10;
  double sum = 0, worst = 0, speedSum = 0, sumWithout = 0;
  int n = 0;
  for(int seed = 1; seed <= seeds; ++seed)
  {
    Filter f;
    Scenario s = scenario(true, seed);
    s.observe = [&](double t, const Eigen::Vector2d&) {
      if(t >= 1.0 && t <= 2.0)
      {
        speedSum += f.model.velocity.norm();
        ++n;
      }
    };
    run(f, s);
    CHECK(f.model.valid && !f.model.lost && f.model.utime == kStart + 3000000);
    const double error = (f.model.position - expected).norm();
    sum += error;
    worst = std::max(worst, error);
    CHECK(f.model.velocity.norm() < 0.05);
    if(seed == 1)
      std::printf("walk towards a static ball: after 3 s (the last 1 s unseen) at (%.3f, %.3f), by hand (%.3f, %.3f)\n",
                  f.model.position.x(), f.model.position.y(), expected.x(), expected.y());
    Filter without;  // the same walk without robot states: the robot-relative model lags behind
    run(without, scenario(false, seed));
    sumWithout += (without.model.position - expected).norm();
  }
  std::printf("  over %d seeds: error mean %.3f m, worst %.3f m; mean |v| while seen %.3f m/s (walking 0.25 m/s); "
              "without odometry: error mean %.3f m\n",
              seeds, sum / seeds, worst, speedSum / n, sumWithout / seeds);
  CHECK(sum / seeds < 0.025);
  CHECK(worst < 0.05);
  CHECK(speedSum / n < 0.05);  // the ball lies still in field terms
  CHECK(sumWithout / seeds > 0.15);
}

/// A robot turning in place at 0.6 rad/s (its odometry heading starts at 3.0 rad, so it crosses
/// ±π) with the ball 1.5 m ahead at the start; percepts for 1 s, then 1 s without.
/// By hand: relative angle -0.6 t; after 2 s -1.2 rad (-68.75°): 1.5 (cos 1.2, -sin 1.2) = (0.544, -1.398).
void testTurnInPlace()
{
  const double start = 3.0, rate = 0.6;
  const Eigen::Vector2d ball = Eigen::Rotation2Dd(start) * Eigen::Vector2d(1.5, 0.0);
  const Eigen::Vector2d expected = 1.5 * Eigen::Vector2d(std::cos(1.2), -std::sin(1.2));
  const int seeds = 10;
  double worstAngle = 0, angleSum = 0, worstPosition = 0;
  for(int seed = 1; seed <= seeds; ++seed)
  {
    Filter f;
    Scenario s;
    s.robot = [&](double t) { return Pose{0.0, 0.0, start + rate * t}; };
    s.ball = [&](double) { return ball; };
    s.perceptsUntil = 1.0;
    s.runUntil = 2.0;
    s.noiseBase = 0.01;
    s.noisePerMeter = 0.02;
    s.seed = seed;
    s.observe = [&](double t, const Eigen::Vector2d&) {
      if(t > 1.0)  // unseen: the angle comes from odometry alone
        worstAngle = std::max(worstAngle, std::fabs(std::atan2(f.model.position.y(), f.model.position.x()) + rate * t));
    };
    run(f, s);
    CHECK(f.model.valid && f.model.utime == kStart + 2000000);
    const double angle = std::atan2(f.model.position.y(), f.model.position.x());
    angleSum += std::fabs(angle + 1.2);
    worstPosition = std::max(worstPosition, (f.model.position - expected).norm());
    CHECK(f.model.velocity.norm() < 0.05);
    if(seed == 1)
      std::printf("turn in place: after 2 s (the last 1 s unseen) at (%.3f, %.3f) = %.2f deg, by hand (%.3f, %.3f) = %.2f deg\n",
                  f.model.position.x(), f.model.position.y(), angle * 180 / M_PI, expected.x(), expected.y(),
                  -1.2 * 180 / M_PI);
  }
  std::printf("  over %d seeds: angle error mean %.2f deg, worst while unseen %.2f deg; worst position error %.3f m\n",
              seeds, angleSum / seeds * 180 / M_PI, worstAngle * 180 / M_PI, worstPosition);
  CHECK(angleSum / seeds < 0.75 * M_PI / 180);
  CHECK(worstAngle < 1.5 * M_PI / 180);
  CHECK(worstPosition < 0.05);
}

/// Rolling friction: a ball rolling off at v0 = 1.2 m/s, decelerating at a = 0.35 m/s^2 (the
/// config's rollingFriction), seen for 2 s (then 0.5 m/s, 1.70 m along), then unseen. By hand
/// it stops after v0/a = 3.43 s, v0^2/(2a) = 2.057 m from its start. The robot stands still.
constexpr double kFriction = 0.35;

Eigen::Vector2d rolling(double t, const Eigen::Vector2d& start, const Eigen::Vector2d& dir, double v0)
{
  const double tStop = v0 / kFriction;
  const double tt = std::min(t, tStop);
  return start + (v0 * tt - 0.5 * kFriction * tt * tt) * dir;
}

void testRollingToAStop()
{
  const Eigen::Vector2d start(0.8, 0.4), dir = Eigen::Vector2d(1.0, -0.5).normalized();
  const double v0 = 1.2;
  const Eigen::Vector2d rest = start + v0 * v0 / (2 * kFriction) * dir;
  auto scenario = [&](unsigned seed, double noiseBase, double noisePerMeter) {
    Scenario s;
    s.robot = [](double) { return Pose{}; };
    s.ball = [&](double t) { return rolling(t, start, dir, v0); };
    s.perceptsUntil = 2.0;
    s.runUntil = 3.95;  // before the 2 s timeout
    s.robotStates = false;
    s.noiseBase = noiseBase;
    s.noisePerMeter = noisePerMeter;
    s.seed = seed;
    return s;
  };
  {  // exact percepts: the model's extrapolation is the hand-computed one
    Filter f;
    Scenario s = scenario(1, 0.0, 0.0);
    double stoppedAt = -1;
    s.observe = [&](double t, const Eigen::Vector2d&) {
      if(t > 2.0 && stoppedAt < 0 && f.model.velocity.norm() == 0.0)
        stoppedAt = t;
    };
    run(f, s);
    std::printf("rolling to a stop: rest by hand (%.3f, %.3f) (%.3f m from the start, after %.2f s); exact percepts: "
                "model (%.4f, %.4f), stopped by the tick at %.2f s\n",
                rest.x(), rest.y(), v0 * v0 / (2 * kFriction), v0 / kFriction, f.model.position.x(), f.model.position.y(),
                stoppedAt);
    CHECK((f.model.position - rest).norm() < 0.002);
    CHECK(stoppedAt > v0 / kFriction - 1e-3 && stoppedAt < v0 / kFriction + 0.1 + 1e-3);  // the first tick after it
    Filter cv({{"rollingFriction", 0.0}});  // the old constant-velocity model on the same percepts
    run(cv, s);
    std::printf("  constant velocity instead: (%.3f, %.3f), %.3f m beyond the rest point\n", cv.model.position.x(),
                cv.model.position.y(), (cv.model.position - rest).norm());
    CHECK((cv.model.position - rest).norm() > 0.5);
  }
  double worst = 0, sum = 0, runOn = 0;
  const int seeds = 10;
  for(int seed = 1; seed <= seeds; ++seed)
  {
    Filter f;
    Scenario s = scenario(seed, 0.01, 0.02);
    Eigen::Vector2d previous = Eigen::Vector2d::Zero();
    double lastStep = 0;
    s.observe = [&](double, const Eigen::Vector2d&) {
      lastStep = (f.model.position - previous).norm();
      previous = f.model.position;
    };
    run(f, s);
    CHECK(f.model.valid && !f.model.lost);
    const double error = (f.model.position - rest).norm();
    worst = std::max(worst, error);
    sum += error;
    runOn = std::max(runOn, lastStep);
    CHECK(f.model.velocity.norm() == 0.0);  // stopped, not creeping
  }
  std::printf("  noisy percepts (1 cm + 2 %% of the distance), %d seeds: rest point error mean %.3f m, worst %.3f m; "
              "last step %.1e m\n", seeds, sum / seeds, worst, runOn);
  CHECK(worst < 0.2);
  CHECK(sum / seeds < 0.1);
  CHECK(runOn == 0.0);  // once stopped the prediction does not run on
}

/// A ball rolling off at 0.8 m/s stops after 2.29 s at 0.914 m; seen until 3.5 s (lying still for
/// 1.2 s), then unseen for 1.9 s: the model holds still at the rest point (it rolls out at most
/// v^2/(2a) of the speed it estimated last, instead of v times 1.9 s).
void testStoppedBallStaysStopped()
{
  const Eigen::Vector2d start(1.0, -0.5), dir(0.0, 1.0);
  const double v0 = 0.8;
  const Eigen::Vector2d rest = start + v0 * v0 / (2 * kFriction) * dir;
  Filter f;
  Scenario s;
  s.robot = [](double) { return Pose{}; };
  s.ball = [&](double t) { return rolling(t, start, dir, v0); };
  s.perceptsUntil = 3.5;
  s.runUntil = 5.4;
  s.noiseBase = 0.01;
  s.noisePerMeter = 0.02;
  double speedAtLastPercept = -1, drift = 0;
  Eigen::Vector2d atLastPercept = Eigen::Vector2d::Zero();
  s.observe = [&](double t, const Eigen::Vector2d&) {
    if(t <= 3.5)
    {
      speedAtLastPercept = f.model.velocity.norm();
      atLastPercept = f.model.position;
    }
    else
      drift = std::max(drift, (f.model.position - atLastPercept).norm());
  };
  run(f, s);
  std::printf("stopped ball: rest (%.3f, %.3f), model (%.3f, %.3f); |v| at the last percept %.3f m/s, "
              "drift while unseen %.4f m\n",
              rest.x(), rest.y(), f.model.position.x(), f.model.position.y(), speedAtLastPercept, drift);
  CHECK(f.model.valid);
  CHECK((f.model.position - rest).norm() < 0.03);
  CHECK(speedAtLastPercept < 0.1);  // the noise of the velocity estimate
  // unseen it rolls out what friction allows from that speed, then lies still (constant velocity: 0.13 m)
  CHECK(drift <= speedAtLastPercept * speedAtLastPercept / (2 * kFriction) + 1e-9);
  CHECK(drift < 0.01);
  CHECK(f.model.velocity.norm() == 0.0);
}

/// Odometry that restarts (the motion process restarted: seq and odometry back to 0) or jumps
/// within a segment is not applied: the model of a static ball 1 m ahead of a standing robot
/// does not move. A walk after the restart is compensated again.
void testOdometryRestartAndJump()
{
  Filter f;
  eeball::processes::OdometryHistory history;
  const Eigen::Vector2d ball(1.0, 0.2);
  auto state = [&](int64_t us, int64_t seq, Pose pose) {
    const std::vector<uint8_t> bytes = encodeRobotState(kStart + us, seq, pose);
    eeball::processes::OdometrySample sample;
    CHECK(eeball::processes::decodeRobotOdometry(bytes.data(), bytes.size(), sample) ==
          eeball::processes::RobotStateResult::ok);
    return history.push(sample);
  };
  auto percept = [&](int64_t us, const Eigen::Vector2d& rel) {
    f.odometry() = history.at(kStart + us);
    f.percept(kStart + us, rel);
  };
  for(int i = 0; i < 30; ++i)  // standing at odometry (5, 1, 0.5)
  {
    state(i * kFrame, 100 + i, Pose{5.0, 1.0, 0.5});
    percept(i * kFrame, ball);
  }
  CHECK(state(30 * kFrame, 0, Pose{}) == eeball::processes::OdometryHistory::PushResult::restarted);
  percept(30 * kFrame, ball);
  CHECK((f.model.position - ball).norm() < 0.01);
  CHECK(state(31 * kFrame, 1, Pose{3.0, 0.0, 0.0}) == eeball::processes::OdometryHistory::PushResult::added);
  f.odometry() = history.at(kStart + 31 * kFrame);  // 3 m in 33 ms: a jump
  f.tick(kStart + 31 * kFrame);
  CHECK((f.model.position - ball).norm() < 0.01);
  // then a real step of 10 cm forward: compensated
  CHECK(state(32 * kFrame, 2, Pose{3.1, 0.0, 0.0}) == eeball::processes::OdometryHistory::PushResult::added);
  f.odometry() = history.at(kStart + 32 * kFrame);
  f.tick(kStart + 32 * kFrame);
  std::printf("odometry restart and jump: model (%.3f, %.3f), expected (%.3f, %.3f)\n", f.model.position.x(),
              f.model.position.y(), ball.x() - 0.1, ball.y());
  CHECK((f.model.position - (ball - Eigen::Vector2d(0.1, 0.0))).norm() < 0.01);
}

/// The process's ROBOT_STATE decoding and odometry history: bad messages are rejected with a
/// reason; interpolation between states (rotation across ±π), staleness, order.
void testRobotStateDecode()
{
  using eeball::processes::decodeRobotOdometry;
  using eeball::processes::OdometrySample;
  using eeball::processes::RobotStateResult;
  OdometrySample out;
  const std::vector<uint8_t> good = encodeRobotState(kStart, 7, Pose{1.5, -0.5, 0.25});
  CHECK(decodeRobotOdometry(good.data(), good.size(), out) == RobotStateResult::ok);
  CHECK(out.utime == kStart && out.seq == 7 && out.x == 1.5 && out.y == -0.5 && out.rotation == 0.25);

  OdometrySample untouched{42, 0, 9, 9, 9};
  auto rejected = [&](const std::vector<uint8_t>& bytes) {
    OdometrySample o = untouched;
    const RobotStateResult r = decodeRobotOdometry(bytes.data(), bytes.size(), o);
    CHECK(o.utime == 42 && o.x == 9);  // nothing written
    return r;
  };
  CHECK(rejected({}) == RobotStateResult::undecodable);
  CHECK(decodeRobotOdometry(nullptr, 10, out) == RobotStateResult::undecodable);
  CHECK(rejected(std::vector<uint8_t>(good.begin(), good.end() - 1)) == RobotStateResult::undecodable);  // truncated
  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  CHECK(rejected(longer) == RobotStateResult::undecodable);  // trailing byte
  std::vector<uint8_t> wrongType = good;
  wrongType[0] ^= 0xff;  // fingerprint
  CHECK(rejected(wrongType) == RobotStateResult::undecodable);
  CHECK(rejected(std::vector<uint8_t>(good.size(), 0xab)) == RobotStateResult::undecodable);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK(rejected(encodeRobotState(kStart, 1, Pose{nan, 0, 0})) == RobotStateResult::nonFinite);
  CHECK(rejected(encodeRobotState(kStart, 1, Pose{0, inf, 0})) == RobotStateResult::nonFinite);
  CHECK(rejected(encodeRobotState(kStart, 1, Pose{0, 0, -inf})) == RobotStateResult::nonFinite);
  CHECK(rejected(encodeRobotState(0, 1, Pose{})) == RobotStateResult::implausible);
  CHECK(rejected(encodeRobotState(-5, 1, Pose{})) == RobotStateResult::implausible);
  CHECK(rejected(encodeRobotState(kStart, 1, Pose{2e4, 0, 0})) == RobotStateResult::implausible);
  {  // the processes' one rule: NaN anywhere (here a joint) makes the whole state invalid, its odometry too
    spl::robot_state_t m{};
    m.utime = kStart;
    const float nanf = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&m.joints[3], &nanf, sizeof nanf);
    std::vector<uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    CHECK(rejected(bytes) == RobotStateResult::nonFinite);
    spl::robot_state_t foot = m;
    foot.joints[3] = 0.f;
    foot.support_foot = 5;  // no such support foot
    std::vector<uint8_t> b2(static_cast<std::size_t>(foot.getEncodedSize()));
    foot.encode(b2.data(), 0, static_cast<int>(b2.size()));
    CHECK(rejected(b2) == RobotStateResult::undecodable);
  }

  using History = eeball::processes::OdometryHistory;
  History h(100000);
  CHECK(!h.at(kStart).valid);  // nothing yet
  CHECK(h.push({kStart, 0, 0.0, 0.0, 3.0}) == History::PushResult::added);
  CHECK(h.push({kStart + 10000, 1, 0.1, 0.2, -3.0}) == History::PushResult::added);  // turned +0.283 across π
  const RobotOdometry mid = h.at(kStart + 2500);
  CHECK(mid.valid);
  CHECK_NEAR(mid.translation.x(), 0.025, 1e-12);
  CHECK_NEAR(mid.translation.y(), 0.05, 1e-12);
  CHECK_NEAR(mid.rotation, 3.0 + 0.25 * (2 * M_PI - 6.0), 1e-12);
  CHECK(h.at(kStart + 10000 + 100000).valid);    // the newest, up to 100 ms later
  CHECK(!h.at(kStart + 10000 + 100001).valid);   // stale
  CHECK(!h.at(kStart - 100001).valid);           // before the history
  CHECK(h.push({kStart + 10000, 2, 9, 9, 9}) == History::PushResult::dropped);  // same time
  CHECK(h.push({kStart + 5000, 3, 9, 9, 9}) == History::PushResult::dropped);   // slightly out of order
  CHECK(h.at(kStart + 10000).translation.x() == 0.1);
  CHECK(h.segment() == 0);
  CHECK(h.push({kStart + 20000, 0, 0, 0, 0}) == History::PushResult::restarted);  // seq went back
  CHECK(h.segment() == 1 && h.size() == 1 && h.at(kStart + 20000).segment == 1);
  CHECK(h.push({kStart - 5000000, 10, 0, 0, 0}) == History::PushResult::restarted);  // time went back 5 s
  CHECK(h.segment() == 2);
}
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {
      {"rolling", testRollingBall}, {"outlier", testOutlierRejected}, {"teleport", testTeleportRestartsTrack},
      {"timeout", testTimeout}, {"walk_towards", testWalkTowardsStaticBall}, {"turn_in_place", testTurnInPlace},
      {"rolling_to_stop", testRollingToAStop}, {"stopped_stays", testStoppedBallStaysStopped},
      {"odometry_restart", testOdometryRestartAndJump}, {"robot_state_decode", testRobotStateDecode}};
  return testing_support::runCases(argc, argv, cases);
}
