// The NAO V6 chain against values computed by hand (trigonometry written out here, not the
// library's transforms), the state buffer's matching by time, the calibration file, and the
// camera_matrix CLI's JSON.
//   kinematics_test <case> [camera_matrix binary]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sys/wait.h>
#include <utility>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "../common/Check.h"
#include "eeball/framework/Config.h"
#include "eeball/kinematics/CameraCalibrationFile.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "eeball/kinematics/RobotStateBuffer.h"

namespace k = eeball::kinematics;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace
{
// NAO V6 figures (m): torso above the sole with straight legs, neck, camera mounts
constexpr double legZ = 0.085 + 0.100 + 0.1029 + 0.04519;  // 0.33309
constexpr double neck = 0.1265;
const Vector3d topMount(0.05871, 0, 0.06364), bottomMount(0.05071, 0, 0.01774);
constexpr double topTilt = 0.0209, bottomTilt = 0.6929;

Matrix3d rotY(double a)
{
  Matrix3d m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
Matrix3d rotZ(double a)
{
  Matrix3d m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}
Matrix3d rotX(double a)
{
  Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}

/// within 2 mm and 0.1 degree (the issue's tolerance; the chain itself agrees to rounding)
void expectPose(const Eigen::Isometry3d& got, const Vector3d& t, const Matrix3d& r, const char* what)
{
  const double dt = (got.translation() - t).norm();
  const double angle = Eigen::AngleAxisd(got.linear() * r.transpose()).angle();
  ++testing_support::checks();
  if(dt > 0.002 || angle > 0.1 * M_PI / 180)
    testing_support::fail(__FILE__, __LINE__,
                          std::string(what) + ": translation off by " + std::to_string(dt * 1000) + " mm, rotation by " +
                              std::to_string(angle * 180 / M_PI) + " deg");
  // and much tighter than that: the hand values use the same figures
  CHECK(dt < 1e-9 && angle < 1e-9);
}

void zeroPosture()
{
  const k::RobotState s;
  CHECK(std::abs(k::torsoToGround(s).translation().z() - 0.33309) < 1e-12);
  expectPose(k::cameraToGround(s, k::Camera::top), {0.05871, 0, 0.52323}, rotY(topTilt), "top, zero posture");
  expectPose(k::cameraToGround(s, k::Camera::bottom), {0.05071, 0, 0.47733}, rotY(bottomTilt), "bottom, zero posture");
}

void headTurnedAndTilted()
{
  // turned left by 90 degrees: the top camera's mount points along +y
  k::RobotState s;
  s.joints[k::headYaw] = M_PI / 2;
  expectPose(k::cameraToGround(s, k::Camera::top), {0, 0.05871, 0.52323}, rotZ(M_PI / 2) * rotY(topTilt), "yaw 90");
  // tilted down by 30 degrees: x = 58.71 cos + 63.64 sin, z = 459.59 - 58.71 sin + 63.64 cos (mm)
  s.joints[k::headYaw] = 0;
  s.joints[k::headPitch] = M_PI / 6;
  const double c = std::cos(M_PI / 6), sn = std::sin(M_PI / 6);
  expectPose(k::cameraToGround(s, k::Camera::top),
             {0.05871 * c + 0.06364 * sn, 0, legZ + neck - 0.05871 * sn + 0.06364 * c}, rotY(M_PI / 6 + topTilt),
             "pitch 30");
  expectPose(k::cameraToGround(s, k::Camera::bottom),
             {0.05071 * c + 0.01774 * sn, 0, legZ + neck - 0.05071 * sn + 0.01774 * c}, rotY(M_PI / 6 + bottomTilt),
             "bottom, pitch 30");
  // both: yaw 0.5 then pitch 0.3 about the turned y axis
  s.joints[k::headYaw] = 0.5;
  s.joints[k::headPitch] = 0.3;
  const Matrix3d head = rotZ(0.5) * rotY(0.3);
  expectPose(k::cameraToGround(s, k::Camera::top), Vector3d(0, 0, legZ + neck) + head * topMount, head * rotY(topTilt),
             "yaw 0.5, pitch 0.3");
}

void kneesBent()
{
  // hips -a, knees 2a, ankles -a: the torso stays upright, the soles flat, both legs alike;
  // torso height = 85 + (100 + 102.9) cos a + 45.19 mm
  const double a = 0.4;
  k::RobotState s;
  for(int hip : {k::lHipPitch, k::rHipPitch})
  {
    s.joints[hip] = -a;
    s.joints[hip + 1] = 2 * a;
    s.joints[hip + 2] = -a;
  }
  const double height = 0.085 + (0.100 + 0.1029) * std::cos(a) + 0.04519;
  CHECK(std::abs(k::torsoToGround(s).translation().z() - height) < 1e-12);
  const Eigen::Isometry3d sole = k::soleInTorso(s, true);
  CHECK(std::abs(sole.translation().x() - (0.100 - 0.1029) * std::sin(a)) < 1e-12);  // knee forward, ankle back
  CHECK(std::abs(sole.translation().y() - 0.050) < 1e-12);
  CHECK(sole.linear().isApprox(Matrix3d::Identity(), 1e-12));
  expectPose(k::cameraToGround(s, k::Camera::top), Vector3d(0, 0, height + neck) + topMount, rotY(topTilt), "knees bent");
  // one leg shorter: with double support the lower sole (the straight leg) is the ground
  k::RobotState one;
  one.joints[k::lHipPitch] = -a;
  one.joints[k::lKneePitch] = 2 * a;
  one.joints[k::lAnklePitch] = -a;
  CHECK(std::abs(k::torsoToGround(one).translation().z() - legZ) < 1e-12);
  one.support = k::Support::left;
  CHECK(std::abs(k::torsoToGround(one).translation().z() - height) < 1e-12);
  one.support = k::Support::right;
  CHECK(std::abs(k::torsoToGround(one).translation().z() - legZ) < 1e-12);
}

void torsoTilted()
{
  // IMU pitch p, roll r: R = RotY(p) RotX(r); the soles at (0, +-50, -333.09) mm in the torso frame
  const double p = 0.12, r = 0.05;
  k::RobotState s;
  s.torsoPitch = p;
  s.torsoRoll = r;
  const Matrix3d R = rotY(p) * rotX(r);
  // z of R * (0, y, -h): -sin(p) * (-h cos r ... ) written out: z = -sin p * 0 + cos p * (y sin r - h cos r)
  const double zLeft = std::cos(p) * (0.05 * std::sin(r) - legZ * std::cos(r));
  const double zRight = std::cos(p) * (-0.05 * std::sin(r) - legZ * std::cos(r));
  const double height = std::max(-zLeft, -zRight);  // double support: the lower sole
  CHECK(std::abs(k::torsoToGround(s).translation().z() - height) < 1e-12);
  expectPose(k::cameraToGround(s, k::Camera::top), Vector3d(0, 0, height) + R * (Vector3d(0, 0, neck) + topMount),
             R * rotY(topTilt), "torso tilted");
  // body calibration adds to the IMU
  k::CameraCalibration c;
  c.bodyPitch = 0.02;
  s.torsoRoll = 0;
  s.torsoPitch = 0.1;
  k::RobotState ref;
  ref.torsoPitch = 0.12;
  CHECK(k::cameraToGround(s, k::Camera::top, {}, c).isApprox(k::cameraToGround(ref, k::Camera::top), 1e-12));
  // camera calibration: pitch adds a rotation about the camera's own y
  k::CameraCalibration cam;
  cam.cameraPitch[0] = 0.01;
  expectPose(k::cameraToGround(k::RobotState{}, k::Camera::top, {}, cam), {0.05871, 0, 0.52323}, rotY(topTilt + 0.01),
             "top pitch calibration");
}

void buffer()
{
  k::RobotStateBuffer b(30000);
  k::RobotState out;
  CHECK(b.at(1000, out) == k::RobotStateBuffer::Result::missing);  // nothing yet
  k::RobotState s0, s1;
  s0.utime = 1'000'000;
  s1.utime = 1'010'000;
  s1.joints[k::headYaw] = 0.2;
  s1.odometry = {0.01, 0, 0.1};
  CHECK(b.push(s0) && b.push(s1));
  CHECK(!b.push(s0));  // out of order
  CHECK(b.at(1'005'000, out) == k::RobotStateBuffer::Result::ok);
  CHECK(std::abs(out.joints[k::headYaw] - 0.1) < 1e-12 && std::abs(out.odometry.x() - 0.005) < 1e-12);
  CHECK(out.utime == 1'005'000);
  CHECK(b.at(999'999, out) == k::RobotStateBuffer::Result::missing);   // before the first
  CHECK(b.at(1'030'000, out) == k::RobotStateBuffer::Result::ok);      // newest held for 20 ms
  CHECK(std::abs(out.joints[k::headYaw] - 0.2) < 1e-12);
  CHECK(b.at(1'040'001, out) == k::RobotStateBuffer::Result::stale);   // 30 ms after the newest
  // a gap wider than the limit is not interpolated
  k::RobotState s2 = s1;
  s2.utime = 1'100'000;
  CHECK(b.push(s2));
  CHECK(b.at(1'050'000, out) == k::RobotStateBuffer::Result::stale);
  // NaN in a state needed for the time
  k::RobotState s3 = s2;
  s3.utime = 1'110'000;
  s3.joints[k::lKneePitch] = NAN;
  CHECK(b.push(s3));
  CHECK(b.at(1'105'000, out) == k::RobotStateBuffer::Result::invalid);
  CHECK(b.at(1'100'000, out) == k::RobotStateBuffer::Result::ok);  // exactly the good state
  // odometry rotation interpolates on the shorter arc
  k::RobotStateBuffer w(30000);
  k::RobotState a, c;
  a.utime = 0;
  a.odometry.z() = M_PI - 0.1;
  c.utime = 10;
  c.odometry.z() = -M_PI + 0.1;
  w.push(a);
  w.push(c);
  CHECK(w.at(5, out) == k::RobotStateBuffer::Result::ok);
  CHECK(std::abs(std::remainder(out.odometry.z() - M_PI, 2 * M_PI)) < 1e-12);
  CHECK(!std::strcmp(k::RobotStateBuffer::name(k::RobotStateBuffer::Result::stale), "state_stale"));
  // hostile times at the ends of int64: no overflow (UBSan), just stale
  k::RobotStateBuffer h(30000);
  k::RobotState lo, hiState;
  lo.utime = INT64_MIN + 1;
  hiState.utime = INT64_MAX - 1;
  h.push(lo);
  h.push(hiState);
  CHECK(h.at(0, out) == k::RobotStateBuffer::Result::stale);
  CHECK(h.at(INT64_MAX, out) == k::RobotStateBuffer::Result::ok);
}

void calibrationFile(const std::string& dir)
{
  const std::string good = dir + "/calibration_good.toml", bad = dir + "/calibration_bad.toml",
                    far = dir + "/calibration_far.toml";
  std::ofstream(good) << "[top]\npitch = 1.5\n[body]\nroll = -0.5\n";
  std::ofstream(bad) << "[top]\npich = 1.5\n";
  std::ofstream(far) << "[bottom]\nyaw = 45.0\n";
  const k::CameraCalibration c = k::loadCameraCalibration(good);
  CHECK(std::abs(c.cameraPitch[0] - 1.5 * M_PI / 180) < 1e-12 && std::abs(c.bodyRoll + 0.5 * M_PI / 180) < 1e-12);
  CHECK(c.cameraPitch[1] == 0 && c.cameraYaw[0] == 0);
  for(const std::string& f : {bad, far})
  {
    bool threw = false;
    try
    {
      k::loadCameraCalibration(f);
    }
    catch(const eeball::framework::ConfigError& e)
    {
      threw = std::string(e.what()).find(f) != std::string::npos;  // names the file
    }
    CHECK(threw);
  }
}

void cli(const std::string& binary, const std::string& dir)
{
  const std::string state = dir + "/state.json";
  std::ofstream(state) << R"({"joints": {"HeadYaw": 0.5, "HeadPitch": 0.3}, "imu": {"roll": 0.0, "pitch": 0.0}})";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen((binary + " --state " + state + " --json").c_str(), "r"), pclose);
  CHECK(p != nullptr);
  if(!p)
    return;
  std::string out;
  char buf[4096];
  while(std::size_t n = std::fread(buf, 1, sizeof buf, p.get()))
    out.append(buf, n);
  const nlohmann::json j = nlohmann::json::parse(out);
  const Matrix3d head = rotZ(0.5) * rotY(0.3);
  const Vector3d t = Vector3d(0, 0, legZ + neck) + head * topMount;
  const Matrix3d r = head * rotY(topTilt);
  Eigen::Isometry3d got = Eigen::Isometry3d::Identity();
  for(int i = 0; i < 3; ++i)
  {
    got.translation()(i) = j["top"]["translation"][i].get<double>();
    for(int c = 0; c < 3; ++c)
      got.linear()(i, c) = j["top"]["rotation"][i][c].get<double>();
  }
  expectPose(got, t, r, "camera_matrix --json");
  const Matrix3d rb = head * rotY(bottomTilt);
  for(int i = 0; i < 3; ++i)
  {
    got.translation()(i) = j["bottom"]["translation"][i].get<double>();
    for(int c = 0; c < 3; ++c)
      got.linear()(i, c) = j["bottom"]["rotation"][i][c].get<double>();
  }
  expectPose(got, Vector3d(0, 0, legZ + neck) + head * bottomMount, rb, "camera_matrix --json bottom");
}
/// stdout of a shell command and its exit status
std::pair<std::string, int> runCommand(const std::string& command)
{
  FILE* p = popen(command.c_str(), "r");
  if(!p)
    return {"", -1};
  std::string out;
  char buf[4096];
  while(std::size_t n = std::fread(buf, 1, sizeof buf, p))
    out.append(buf, n);
  const int status = pclose(p);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

/// Two robots with different calibrations from one data root: camera_matrix --robot NAME reads
/// config/robot/calibration.toml with the robot's overlay config/robots/NAME/robot/calibration.toml.
void cliRobots(const std::string& binary, const std::string& dir)
{
  namespace fs = std::filesystem;
  const fs::path root = fs::path(dir) / "two_robots";
  fs::remove_all(root);
  auto write = [&](const std::string& rel, const std::string& text) {
    fs::create_directories((root / rel).parent_path());
    std::ofstream(root / rel) << text;
  };
  write("config/robot/calibration.toml", "[top]\nroll = 0.0\npitch = 0.0\n[bottom]\nroll = 0.0\n");
  write("config/robots/nao-a/robot/calibration.toml", "[top]\npitch = 2.0\n");
  write("config/robots/nao-b/robot/calibration.toml", "[top]\npitch = -1.0\n[bottom]\nroll = 0.5\n");
  const std::string state = dir + "/robots_state.json";
  std::ofstream(state) << R"({"joints": {"HeadYaw": 0.2, "HeadPitch": 0.1}, "imu": {"roll": 0.0, "pitch": 0.0}})";
  const std::string env = "EEBALL_DATA_DIR=" + root.string() + " ";
  auto poseOf = [&](const std::string& robot, const char* camera) {
    const auto [out, rc] = runCommand(env + binary + " --state " + state + " --json --robot " + robot);
    CHECK(rc == 0);
    Eigen::Isometry3d got = Eigen::Isometry3d::Identity();
    const nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
    CHECK(!j.is_discarded() && j.contains(camera));
    if(j.is_discarded() || !j.contains(camera))
      return got;
    for(int i = 0; i < 3; ++i)
    {
      got.translation()(i) = j[camera]["translation"][i].get<double>();
      for(int c = 0; c < 3; ++c)
        got.linear()(i, c) = j[camera]["rotation"][i][c].get<double>();
    }
    return got;
  };
  k::RobotState s;
  s.joints[k::headYaw] = 0.2;
  s.joints[k::headPitch] = 0.1;
  const double deg = M_PI / 180.0;
  k::CameraCalibration a, b;
  a.cameraPitch[0] = 2.0 * deg;
  b.cameraPitch[0] = -1.0 * deg;
  b.cameraRoll[1] = 0.5 * deg;
  const auto near = [](const Eigen::Isometry3d& x, const Eigen::Isometry3d& y) {
    return (x.matrix() - y.matrix()).cwiseAbs().maxCoeff() < 1e-6;
  };
  const Eigen::Isometry3d aTop = poseOf("nao-a", "top"), bTop = poseOf("nao-b", "top");
  CHECK(near(aTop, k::cameraToGround(s, k::Camera::top, {}, a)));
  CHECK(near(bTop, k::cameraToGround(s, k::Camera::top, {}, b)));
  CHECK(near(poseOf("nao-a", "bottom"), k::cameraToGround(s, k::Camera::bottom, {}, a)));
  CHECK(near(poseOf("nao-b", "bottom"), k::cameraToGround(s, k::Camera::bottom, {}, b)));
  CHECK(!near(aTop, bTop));
  // a robot without its folder is refused, naming the known ones
  const auto [out, rc] = runCommand(env + binary + " --state " + state + " --robot nao-c 2>&1");
  CHECK(rc == 2);
  CHECK(out.find("unknown robot 'nao-c'") != std::string::npos && out.find("known: nao-a, nao-b") != std::string::npos);
}
} // namespace

int main(int argc, char** argv)
{
  // cli: the camera_matrix binary as the argument after the case name
  const std::string binary = argc > 2 ? argv[2] : "";
  const std::string dir = TEST_TMP_DIR;
  const testing_support::Cases cases = {{"zero_posture", zeroPosture},
                                        {"head", headTurnedAndTilted},
                                        {"knees_bent", kneesBent},
                                        {"torso_tilted", torsoTilted},
                                        {"buffer", buffer},
                                        {"calibration_file", [&] { calibrationFile(dir); }},
                                        {"cli", [&] { cli(binary, dir); }},
                                        {"cli_robots", [&] { cliRobots(binary, dir); }}};
  return testing_support::runCases(argc, argv, cases, 1);
}
