// RobotStateReceiver: robot_state_t off the wire without trusting its bytes (wrong size,
// fingerprint, support foot, implausible time or odometry: counted and dropped), NaN states kept for
// the provider to reject, time order, a publisher restart, and the snapshot the processing thread copies.
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "../common/Check.h"
#include "eeball/infrastructure/RobotStateReceiver.h"
#include "spl/robot_state_t.hpp"
#include "spl/timing_t.hpp"

using eeball::infrastructure::RobotStateReceiver;

namespace
{
spl::robot_state_t message(int64_t utime)
{
  spl::robot_state_t m{};
  m.utime = utime;
  m.seq = utime / 10000;
  for(int j = 0; j < 25; ++j)
    m.joints[j] = 0.01f * static_cast<float>(j);
  m.torso_roll = 0.02f;
  m.torso_pitch = -0.03f;
  m.support_foot = spl::robot_state_t::SUPPORT_LEFT;
  m.odometry_x = 1.5;
  m.odometry_y = -0.25;
  m.odometry_rotation = 0.75;
  return m;
}

template<typename M> std::vector<uint8_t> encode(const M& m)
{
  std::vector<uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

RobotStateReceiver::Result push(RobotStateReceiver& r, const std::vector<uint8_t>& b)
{
  return r.push(b.data(), b.size());
}

void testDecode()
{
  RobotStateReceiver r;
  const std::vector<uint8_t> good = encode(message(1'000'000));
  CHECK(push(r, good) == RobotStateReceiver::Result::ok);
  RobotStates snap;
  r.snapshot(snap);
  CHECK(snap.states.size() == 1);
  const auto& s = snap.states[0];
  CHECK(s.utime == 1'000'000);
  CHECK_NEAR(s.joints[eeball::kinematics::lAnkleRoll], 0.12, 1e-6);
  CHECK_NEAR(s.torsoRoll, 0.02, 1e-7);
  CHECK_NEAR(s.torsoPitch, -0.03, 1e-7);
  CHECK(s.support == eeball::kinematics::Support::left);
  CHECK(s.odometry.x() == 1.5 && s.odometry.y() == -0.25 && s.odometry.z() == 0.75);

  // every kind of garbage: counted, dropped, never kept
  std::vector<std::vector<uint8_t>> bad;
  bad.push_back({});                                                  // empty
  bad.push_back(std::vector<uint8_t>(good.begin(), good.begin() + 20));  // truncated
  std::vector<uint8_t> padded = encode(message(1'010'000));
  padded.push_back(0);
  bad.push_back(padded);                                              // one byte too many
  std::vector<uint8_t> wrongHash = encode(message(1'020'000));
  wrongHash[3] ^= 0xff;
  bad.push_back(wrongHash);                                           // another fingerprint
  bad.push_back(encode(spl::timing_t{}));                             // another type on the channel
  spl::robot_state_t support = message(1'030'000);
  support.support_foot = 7;
  bad.push_back(encode(support));                                     // unknown support foot
  bad.push_back(std::vector<uint8_t>(good.size(), 0xAB));             // right size, random bytes
  for(const auto& b : bad)
  {
    std::string detail;
    CHECK(r.push(b.data(), b.size(), &detail) == RobotStateReceiver::Result::decodeFailed);
    CHECK(!detail.empty());
  }
  CHECK(r.push(nullptr, 0) == RobotStateReceiver::Result::decodeFailed);
  CHECK(r.received() == 1 + static_cast<int64_t>(bad.size()) + 1);
  CHECK(r.rejected() == static_cast<int64_t>(bad.size()) + 1);
  r.snapshot(snap);
  CHECK(snap.states.size() == 1);
  CHECK(snap.rejected == r.rejected() && snap.received == r.received());

  // NaN and infinity decode and are kept: the frame that needs the state is rejected later
  spl::robot_state_t nan = message(1'040'000);
  nan.joints[1] = std::numeric_limits<float>::quiet_NaN();
  nan.torso_pitch = std::numeric_limits<float>::infinity();
  CHECK(push(r, encode(nan)) == RobotStateReceiver::Result::ok);
  r.snapshot(snap);
  CHECK(snap.states.size() == 2);
  CHECK(std::isnan(snap.states[1].joints[1]));
  CHECK(!snap.states[1].finite());
}

void testOrderAndRestart()
{
  RobotStateReceiver r(4, 1'000'000);
  for(int64_t t : {1'000'000, 1'010'000, 1'020'000})
    CHECK(push(r, encode(message(t))) == RobotStateReceiver::Result::ok);
  CHECK(push(r, encode(message(1'020'000))) == RobotStateReceiver::Result::outOfOrder);   // repeated
  CHECK(push(r, encode(message(1'015'000))) == RobotStateReceiver::Result::outOfOrder);   // late
  CHECK(r.rejected() == 2);
  RobotStates snap;
  r.snapshot(snap);
  CHECK(snap.states.size() == 3);
  const int64_t v = snap.version;
  r.snapshot(snap);  // nothing new: the same version, nothing copied
  CHECK(snap.version == v);
  // capacity: the oldest go first
  for(int64_t t : {1'030'000, 1'040'000})
    CHECK(push(r, encode(message(t))) == RobotStateReceiver::Result::ok);
  r.snapshot(snap);
  CHECK(snap.version != v);
  CHECK(snap.states.size() == 4);
  CHECK(snap.states.front().utime == 1'010'000 && snap.states.back().utime == 1'040'000);
  // the publisher restarts with a clock 1.02 s back: its old states are dropped, the new ones kept
  CHECK(push(r, encode(message(20'000))) == RobotStateReceiver::Result::ok);
  r.snapshot(snap);
  CHECK(snap.states.size() == 1);
  CHECK(snap.states[0].utime == 20'000);
  // extreme utimes do not overflow anything; a time <= 0 is implausible (counted, dropped)
  CHECK(push(r, encode(message(std::numeric_limits<int64_t>::max()))) == RobotStateReceiver::Result::ok);
  const int64_t before = r.rejected();
  std::string detail;
  for(int64_t t : {int64_t(0), int64_t(-5'000'000), std::numeric_limits<int64_t>::min()})
  {
    const std::vector<uint8_t> b = encode(message(t));
    CHECK(r.push(b.data(), b.size(), &detail) == RobotStateReceiver::Result::implausible);
    CHECK(detail.find("utime") != std::string::npos);
  }
  spl::robot_state_t far = message(std::numeric_limits<int64_t>::max());
  far.odometry_x = 2e4;  // 20 km: a broken counter
  CHECK(push(r, encode(far)) == RobotStateReceiver::Result::implausible);
  CHECK(r.rejected() == before + 4);
  r.snapshot(snap);
  CHECK(snap.states.size() == 2 && snap.states.back().utime == std::numeric_limits<int64_t>::max());
}
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {{"decode", testDecode}, {"order_restart", testOrderAndRestart}};
  return testing_support::runCases(argc, argv, cases);
}
