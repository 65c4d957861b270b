// The camera process's parts outside main(): the command line, the camera files per camera, the
// image_t fields, the summary, and the LCM parts (frame ids, acknowledgements, poses from
// ROBOT_STATE) on an in-process LCM (memq://), so no network is used.
#include <cmath>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "../common/Check.h"
#include "eeball/camera/CameraConfigSet.h"
#include "eeball/camera/CameraOptions.h"
#include "eeball/camera/CameraStats.h"
#include "eeball/camera/FrameAcks.h"
#include "eeball/camera/FramePublisher.h"
#include "eeball/camera/ImageFields.h"
#include "eeball/camera/LcmWait.h"
#include "eeball/camera/StatePose.h"
#include "eeball/framework/Stopwatch.h"
#include "eeball/infrastructure/RawSubscription.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "spl/image_t.hpp"
#include "spl/robot_state_t.hpp"
#include "spl/timing_t.hpp"

using namespace eeball::camera;

namespace
{
CameraOptions parse(std::vector<std::string> args)
{
  args.insert(args.begin(), "camera");
  std::vector<const char*> argv;
  for(const auto& a : args)
    argv.push_back(a.c_str());
  return parseCameraOptions(int(argv.size()), argv.data());
}

/// The UsageError message of parsing args ("" if it parses).
std::string usageError(const std::vector<std::string>& args)
{
  try
  {
    parse(args);
  }
  catch(const UsageError& e)
  {
    return e.what();
  }
  return "";
}

void expectUsageError(const std::vector<std::string>& args, const std::string& fragment)
{
  const std::string msg = usageError(args);
  CHECK(!msg.empty());
  if(msg.find(fragment) == std::string::npos)
    testing_support::fail(__FILE__, __LINE__, "usage error '" + msg + "' lacks '" + fragment + "'");
}

template<typename M> void publish(lcm::LCM& lcm, const std::string& channel, const M& m) { lcm.publish(channel, &m); }

spl::robot_state_t robotState(int64_t utime, float headPitch)
{
  spl::robot_state_t m{};
  m.utime = utime;
  m.seq = utime / 10000;
  m.joints[spl::robot_state_t::HEAD_PITCH] = headPitch;
  m.support_foot = spl::robot_state_t::SUPPORT_BOTH;
  return m;
}
} // namespace

TEST_CASE(options_sources)
{
  const CameraOptions a = parse({"--folder", "frames", "--camera", "bottom", "--rate", "12.5", "--count", "7", "--json"});
  CHECK(a.folder == "frames" && a.device.empty() && a.video.empty());
  CHECK(a.camera && *a.camera == 1);
  CHECK(a.rate == 12.5 && a.count == 7 && a.json && !a.quiet);
  const CameraOptions d = parse({"--device", "/dev/video0", "--size", "1280x960", "--fps", "15"});
  CHECK(d.device == "/dev/video0" && d.width == 1280 && d.height == 960 && d.fps == 15);
  CHECK(!d.camera && d.ackChannel == "PERCEPTION_TIMING" && d.stateMaxAgeMs == 30 && d.stateWaitMs == 1000);
  // --help wins over what follows it; the text names every source
  CHECK(parse({"--help", "--bogus"}).help);
  const std::string usage = cameraUsage();
  CHECK(usage.find("--device PATH") != std::string::npos && usage.find("--folder DIR") != std::string::npos &&
        usage.find("--video FILE") != std::string::npos);
  expectUsageError({}, "no source");
  expectUsageError({"--folder", "a", "--video", "b"}, "only one of");
  expectUsageError({"--folder"}, "--folder needs a value");
}

TEST_CASE(options_ranges)
{
  expectUsageError({"--folder", ".", "--rate", "0"}, "--rate");
  expectUsageError({"--folder", ".", "--rate", "nan"}, "--rate");
  expectUsageError({"--device", "d", "--fps", "0"}, "--fps needs an integer in [1, 240]");
  expectUsageError({"--device", "d", "--size", "641x480"}, "--size");
  expectUsageError({"--device", "d", "--size", "640"}, "--size");
  expectUsageError({"--video", "x.avi", "--pose-from-robot-state", "--state-wait-ms", "-1"}, "--state-wait-ms needs an integer");
  expectUsageError({"--folder", ".", "--count", "0"}, "--count");
  expectUsageError({"--folder", ".", "--jpeg-quality", "101"}, "--jpeg-quality");
  expectUsageError({"--folder", ".", "--camera", "left"}, "--camera must be top or bottom");
  expectUsageError({"--folder", ".", "--format", "png"}, "--format must be");
  expectUsageError({"--folder", ".", "--bogus"}, "unknown argument");
  CHECK(parse({"--folder", ".", "--state-wait-ms", "0"}).stateWaitMs == 0);  // the bounds themselves are allowed
  CHECK(parse({"--folder", ".", "--jpeg-quality", "100"}).jpegQuality == 100);
}

TEST_CASE(options_combinations)
{
  expectUsageError({"--folder", ".", "--pose-from-sidecar", "--pose-from-robot-state"}, "exclude each other");
  expectUsageError({"--video", "x.avi", "--pose-from-sidecar"}, "needs --folder");
  expectUsageError({"--video", "x.avi", "--sidecar-utime"}, "--sidecar-utime needs --folder");
  expectUsageError({"--device", "/dev/video0", "--format", "mjpeg"}, "are for --folder and --video");
  expectUsageError({"--device", "/dev/video0", "--loop"}, "are for --folder and --video");
  expectUsageError({"--folder", ".", "--fps", "30"}, "are for --device");
  CHECK(usageError({"--folder", ".", "--pose-from-sidecar", "--sidecar-utime", "--loop"}).empty());
  // --format nv12: folder frames as NV12; a device is asked for NV12
  const CameraOptions f = parse({"--folder", ".", "--format", "nv12"});
  CHECK(f.nv12 && !f.mjpeg);
  const CameraOptions d = parse({"--device", "/dev/video0", "--format", "nv12"});
  CHECK(d.nv12 && !d.mjpeg);
  CHECK(!parse({"--folder", ".", "--format", "mjpeg"}).nv12 && !parse({"--folder", "."}).nv12);
}

TEST_CASE(config_set)
{
  // --config is the file of --camera, or of the only camera when none is named
  CameraConfigSet named("my.toml", 1);
  CHECK(named.fileOf(1) == "my.toml");
  CHECK(named.fileOf(0) == defaultCameraFile(0));
  CameraConfigSet only("my.toml", std::nullopt);
  CHECK(only.fileOf(0) == "my.toml" && only.fileOf(1) == "my.toml");
  CameraConfigSet defaults("", 0);
  CHECK(defaults.fileOf(0).size() > 15 && defaults.fileOf(0).substr(defaults.fileOf(0).size() - 15) == "camera/top.toml");
  CHECK(defaults.fileOf(1) == defaultCameraFile(1) && defaults.fileOf(1) != defaults.fileOf(0));
  // read once: the same object on the second call
  CameraConfigSet shipped(std::string(EEBALL_SOURCE_DIR) + "/config/camera/bottom.toml", 1);
  const CameraConfig& c = shipped.get(1);
  CHECK(&shipped.get(1) == &c);
  CHECK(c.intrinsics.fx > 0 && c.intrinsics.width > 0);
  CHECK_THROWS_WITH(CameraConfigSet("/nonexistent/top.toml", 0).get(0), "/nonexistent/top.toml");
}

TEST_CASE(image_fields)
{
  Intrinsics ref;
  ref.width = 640;
  ref.height = 480;
  ref.fx = 560;
  ref.fy = 558;
  ref.cx = 320;
  ref.cy = 240;
  spl::image_t m{};
  m.width = 1280;
  m.height = 960;
  fillIntrinsics(m, ref);
  CHECK_NEAR(m.fx, 1120, 1e-9);
  CHECK_NEAR(m.fy, 1116, 1e-9);
  CHECK_NEAR(m.cx, 640, 1e-9);
  CHECK_NEAR(m.cy, 480, 1e-9);

  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.05, -0.01, 0.45);
  setPose(m, pose);
  CHECK_NEAR(m.rotation[2], pose.linear()(0, 2), 0.0);  // row-major
  CHECK_NEAR(m.rotation[6], pose.linear()(2, 0), 0.0);
  CHECK(m.rotation[2] != m.rotation[6]);
  CHECK_NEAR(m.translation[2], 0.45, 0.0);
  clearPose(m);
  double sum = 0;
  for(double v : m.rotation)
    sum += std::fabs(v);
  for(double v : m.translation)
    sum += std::fabs(v);
  CHECK(sum == 0.0);
}

TEST_CASE(summary)
{
  CameraStats s;
  s.published[0] = 5;
  s.published[1] = 3;
  s.skipped = 2;
  s.stateRejects["state_missing"] = 4;
  s.stateRejects["state_stale"] = 1;
  s.robotStates = 9;
  const auto j = nlohmann::json::parse(summaryJson(s, nullptr));
  CHECK(j["published"] == 8 && j["published_top"] == 5 && j["published_bottom"] == 3 && j["skipped"] == 2);
  CHECK(j["state_rejects"]["state_missing"] == 4 && j["state_rejects"]["state_stale"] == 1);
  CHECK(j["robot_states"] == 9 && !j.contains("device"));
  V4l2Source::Counters dev;
  dev.frames = 11;
  dev.reopens = 1;
  const auto jd = nlohmann::json::parse(summaryJson(s, &dev));
  CHECK(jd["device"]["frames"] == 11 && jd["device"]["reopens"] == 1);

  CameraOptions a;
  CHECK(summaryLine(a, s, nullptr) == "camera: published 8 frames (top 5, bottom 3), skipped 2 unreadable");
  a.poseFromState = true;
  const std::string line = summaryLine(a, s, &dev);
  CHECK(line.find("5 dropped without a robot state ( state_missing=4 state_stale=1 )") != std::string::npos);
  CHECK(line.find("device: 0 stalls, 0 losses, 0 corrupt, 1 reopens") != std::string::npos);
}

TEST_CASE(publisher_frame_ids)
{
  lcm::LCM lcm("memq://");
  CHECK(lcm.good());
  std::vector<std::pair<std::string, int64_t>> got;
  eeball::infrastructure::RawSubscriptions subs(lcm);
  for(const char* ch : {"CAMERA_TOP", "CAMERA_BOTTOM"})
    subs.subscribe(ch, [&](const uint8_t* data, std::size_t size, const char* channel) {
      spl::image_t m;
      if(m.decode(data, 0, int(size)) == int(size))
        got.emplace_back(channel, m.frame_id);
    });
  CameraStats stats;
  FramePublisher pub(lcm, 100);
  spl::image_t m{};
  for(int camera : {0, 1, 0, 0, 1})
  {
    m.camera = int8_t(camera);
    pub.publish(m, stats);
  }
  drain(lcm);
  CHECK(stats.published[0] == 3 && stats.published[1] == 2 && stats.total() == 5);
  const std::vector<std::pair<std::string, int64_t>> want = {
      {"CAMERA_TOP", 100}, {"CAMERA_BOTTOM", 100}, {"CAMERA_TOP", 101}, {"CAMERA_TOP", 102}, {"CAMERA_BOTTOM", 101}};
  CHECK(got == want);
  // without a first id: 30 Hz periods since the epoch, above any id a restarted process used before
  FramePublisher later(lcm, std::nullopt);
  m.camera = 0;
  CHECK(later.publish(m, stats) >= eeball::framework::wallMicros() / 33333 - 1);
}

TEST_CASE(acks)
{
  lcm::LCM lcm("memq://");
  FrameAcks acks(lcm, "PERCEPTION_TIMING");
  CHECK(!acks.acked(0, 0));
  spl::timing_t t{};
  t.camera = 1;
  t.frame_id = 41;
  publish(lcm, "PERCEPTION_TIMING", t);
  t.frame_id = 40;  // an older record does not take the acknowledgement back
  publish(lcm, "PERCEPTION_TIMING", t);
  t.camera = 7;  // no such camera: ignored
  t.frame_id = 1000;
  publish(lcm, "PERCEPTION_TIMING", t);
  const uint8_t junk[3] = {1, 2, 3};
  lcm.publish("PERCEPTION_TIMING", junk, 3);
  drain(lcm);
  CHECK(acks.acked(1, 41) && acks.acked(1, 12) && !acks.acked(1, 42));
  CHECK(!acks.acked(0, 41));
}

TEST_CASE(state_pose)
{
  lcm::LCM lcm("memq://");
  CameraStats stats;
  StatePose sp(lcm, "ROBOT_STATE", 30, stats);
  CHECK(!sp.waitForFirstState(0));
  Eigen::Isometry3d pose;
  CHECK(!sp.pose(1'000'000, 0, pose));
  CHECK(stats.stateRejects["state_missing"] == 1);

  publish(lcm, "ROBOT_STATE", robotState(1'000'000, 0.0f));
  publish(lcm, "ROBOT_STATE", robotState(1'010'000, 0.2f));
  const uint8_t junk[5] = {0, 1, 2, 3, 4};
  lcm.publish("ROBOT_STATE", junk, 5);
  CHECK(sp.waitForFirstState(100));
  drain(lcm);
  CHECK(stats.robotStates == 3 && stats.robotStatesRejected == 1);

  // half-way between the two states: the pose of the interpolated head pitch
  CHECK(sp.pose(1'005'000, 1, pose));
  eeball::kinematics::RobotState mid;
  mid.utime = 1'005'000;
  mid.joints[eeball::kinematics::Joint::headPitch] = 0.1;
  const Eigen::Isometry3d want = eeball::kinematics::cameraToGround(mid, eeball::kinematics::Camera::bottom);
  CHECK((pose.matrix() - want.matrix()).cwiseAbs().maxCoeff() < 1e-6);
  // a capture long after the newest state: stale, counted
  CHECK(!sp.pose(1'200'000, 1, pose));
  CHECK(stats.stateRejects.size() == 2 && stats.stateRejects.count("state_stale") == 1);
}

int main(int argc, char** argv) { return testing_support::runRegisteredCases(argc, argv); }
