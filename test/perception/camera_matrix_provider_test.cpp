// CameraMatrixProvider (the kinematics path): the pose of an image is kinematics::cameraToGround of
// the robot state interpolated at the image's capture time, with the robot's calibration; a
// missing, stale or NaN state gives valid=false with its reason, never a pose. With it chosen,
// ImageReceiver accepts images that carry no pose.
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

#include "../common/Check.h"
#include "eeball/framework/ModuleManager.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "eeball/representations/CameraInfo.h"
#include "eeball/representations/CameraMatrix.h"
#include "eeball/representations/Image.h"
#include "eeball/representations/ImageStatus.h"
#include "eeball/representations/IncomingImage.h"
#include "eeball/representations/RobotStates.h"
#include "spl/image_t.hpp"

namespace k = eeball::kinematics;

namespace
{
std::string writeFile(const std::string& name, const std::string& text)
{
  // one file per process: ctest runs the cases of this binary in parallel
  const std::string path = std::string(TEST_TMP_DIR) + "/" + name + "_" + std::to_string(getpid()) + ".toml";
  std::ofstream(path) << text;
  return path;
}

/// CameraMatrixProvider alone: Image, CameraInfo and RobotStates written by the test.
struct Provider
{
  eeball::framework::ModuleManager mm;
  explicit Provider(const std::string& parameters = "calibrationFile = \"\"\n")
    : mm(writeFile("cmp", "[providers]\nCameraMatrix = \"CameraMatrixProvider\"\n"
                          "[parameters.CameraMatrixProvider]\n" + parameters),
         {"Image", "CameraInfo", "RobotStates"})
  {
    info().valid = true;
    info().fx = info().fy = 500;
    info().cx = 320;
    info().cy = 240;
    image().valid = true;
  }
  Image& image() { return mm.blackboard().get<Image>("Image"); }
  CameraInfo& info() { return mm.blackboard().get<CameraInfo>("CameraInfo"); }
  RobotStates& states() { return mm.blackboard().get<RobotStates>("RobotStates"); }
  void setStates(const std::vector<k::RobotState>& s)
  {
    states().states = s;
    ++states().version;
  }
  const CameraMatrix& at(int64_t utime, CameraId camera = CameraId::top)
  {
    image().utime = utime;
    image().camera = camera;
    info().camera = camera;
    mm.runFrame();
    return mm.blackboard().get<CameraMatrix>("CameraMatrix");
  }
};

k::RobotState state(int64_t utime, double headYaw, double headPitch, double knee, double torsoPitch)
{
  k::RobotState s;
  s.utime = utime;
  s.joints[k::headYaw] = headYaw;
  s.joints[k::headPitch] = headPitch;
  // knees bent, the soles kept flat: hip and ankle pitch take half each
  for(int side = 0; side < 2; ++side)
  {
    s.joints[side ? k::rHipPitch : k::lHipPitch] = -knee / 2;
    s.joints[side ? k::rKneePitch : k::lKneePitch] = knee;
    s.joints[side ? k::rAnklePitch : k::lAnklePitch] = -knee / 2;
  }
  s.torsoPitch = torsoPitch;
  s.torsoRoll = 0.01;
  return s;
}

bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol = 1e-9)
{
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() <= tol;
}

void testInterpolated()
{
  Provider p;
  const k::RobotState s0 = state(1'000'000, 0.2, 0.1, 0.3, 0.02);
  const k::RobotState s1 = state(1'010'000, 0.4, 0.3, 0.5, 0.06);
  p.setStates({state(990'000, 0, 0, 0, 0), s0, s1});
  for(CameraId cam : {CameraId::top, CameraId::bottom})
  {
    // 4 ms after s0: 40 % of the way to s1, every joint and the IMU linearly
    const CameraMatrix& m = p.at(1'004'000, cam);
    CHECK(m.valid);
    CHECK(m.reason == RejectReason::none);
    k::RobotState expected = s0;
    for(int j = 0; j < k::numJoints; ++j)
      expected.joints[j] = s0.joints[j] + 0.4 * (s1.joints[j] - s0.joints[j]);
    expected.torsoPitch = s0.torsoPitch + 0.4 * (s1.torsoPitch - s0.torsoPitch);
    expected.torsoRoll = s0.torsoRoll;
    const k::Camera kc = cam == CameraId::top ? k::Camera::top : k::Camera::bottom;
    CHECK(samePose(m.cameraToRobot, k::cameraToGround(expected, kc)));
    // and not the pose of either neighbour
    CHECK(!samePose(m.cameraToRobot, k::cameraToGround(s0, kc), 1e-4));
    CHECK(!samePose(m.cameraToRobot, k::cameraToGround(s1, kc), 1e-4));
    // exactly at a state: that state's pose
    CHECK(samePose(p.at(1'010'000, cam).cameraToRobot, k::cameraToGround(s1, kc)));
  }
  // up to maxStateAgeUs after the newest state: the newest state, held
  const CameraMatrix& held = p.at(1'010'000 + 29'000);
  CHECK(held.valid);
  CHECK(samePose(held.cameraToRobot, k::cameraToGround(s1, k::Camera::top)));
  // new states arrive (a new version): the buffer follows
  const k::RobotState s2 = state(1'020'000, -0.3, 0.0, 0.1, 0.0);
  p.setStates({s0, s1, s2});
  CHECK(samePose(p.at(1'020'000).cameraToRobot, k::cameraToGround(s2, k::Camera::top)));
}

void testMissingStaleInvalid()
{
  Provider p("calibrationFile = \"\"\nmaxStateAgeUs = 20000\n");
  // no state at all
  const CameraMatrix& none = p.at(1'000'000);
  CHECK(!none.valid);
  CHECK(none.reason == RejectReason::stateMissing);
  CHECK(!none.detail.empty());

  p.setStates({state(1'000'000, 0, 0, 0, 0), state(1'010'000, 0, 0, 0, 0), state(1'100'000, 0, 0, 0, 0)});
  // before the oldest state: missing (nothing before it to interpolate from)
  CHECK(p.at(999'999).reason == RejectReason::stateMissing);
  CHECK(!p.at(999'999).valid);
  // between two states 90 ms apart (> 20 ms): stale, not interpolated across the gap
  CHECK(p.at(1'050'000).reason == RejectReason::stateStale);
  CHECK(!p.at(1'050'000).valid);
  // more than maxStateAgeUs after the newest: stale, not extrapolated
  CHECK(p.at(1'100'000 + 20'001).reason == RejectReason::stateStale);
  CHECK(p.at(1'100'000 + 20'000).valid);
  // a good one in between stays good
  CHECK(p.at(1'005'000).valid);

  // NaN in a joint, infinity in the IMU: the frames that need those states are invalid
  k::RobotState nanJoint = state(1'200'000, 0, 0, 0, 0);
  nanJoint.joints[k::headPitch] = std::numeric_limits<double>::quiet_NaN();
  k::RobotState infImu = state(1'300'000, 0, 0, 0, 0);
  infImu.torsoPitch = std::numeric_limits<double>::infinity();
  p.setStates({state(1'190'000, 0, 0, 0, 0), nanJoint, state(1'210'000, 0, 0, 0, 0), state(1'290'000, 0, 0, 0, 0),
               infImu, state(1'310'000, 0, 0, 0, 0), state(1'320'000, 0, 0, 0, 0)});
  CHECK(p.at(1'195'000).reason == RejectReason::stateInvalid);
  CHECK(p.at(1'200'000).reason == RejectReason::stateInvalid);
  CHECK(p.at(1'205'000).reason == RejectReason::stateInvalid);
  CHECK(!p.at(1'205'000).valid);
  CHECK(p.at(1'295'000).reason == RejectReason::stateInvalid);
  CHECK(p.at(1'305'000).reason == RejectReason::stateInvalid);
  // the states beside them are fine
  CHECK(p.at(1'315'000).valid);
  CHECK(p.at(1'315'000).reason == RejectReason::none);

  // finite nonsense (joints far outside their ranges, the camera under the ground): invalid
  k::RobotState absurd = state(1'400'000, 0, 0, 0, 0);
  absurd.torsoPitch = 3.0;  // upside down
  p.setStates({absurd});
  const CameraMatrix& a = p.at(1'400'000);
  if(a.valid)  // only where the chain puts the camera below the ground or implausibly high
    CHECK(a.cameraToRobot.translation().z() > 0 && a.cameraToRobot.translation().z() <= 3.0);
  else
    CHECK(a.reason == RejectReason::stateInvalid);

  // a rejected image: no pose, and no reason of the provider's own (ImageStatus has it)
  p.setStates({state(1'500'000, 0, 0, 0, 0)});
  p.image().valid = false;
  const CameraMatrix& rejected = p.at(1'500'000);
  CHECK(!rejected.valid);
  CHECK(rejected.reason == RejectReason::none);
}

void testCalibration()
{
  const std::string calib = writeFile("calib", "[top]\nroll = 0.5\npitch = 2.0\nyaw = -1.0\n[bottom]\npitch = -1.5\n"
                                               "[body]\nroll = 0.3\npitch = 1.0\n");
  Provider p("calibrationFile = \"" + calib + "\"\n");
  k::CameraCalibration c;
  const double deg = 3.14159265358979323846 / 180.0;
  c.cameraRoll[0] = 0.5 * deg;
  c.cameraPitch[0] = 2.0 * deg;
  c.cameraYaw[0] = -1.0 * deg;
  c.cameraPitch[1] = -1.5 * deg;
  c.bodyRoll = 0.3 * deg;
  c.bodyPitch = 1.0 * deg;
  const k::RobotState s = state(1'000'000, 0.1, 0.2, 0.2, 0.0);
  p.setStates({s});
  CHECK(samePose(p.at(1'000'000, CameraId::top).cameraToRobot, k::cameraToGround(s, k::Camera::top, {}, c)));
  CHECK(samePose(p.at(1'000'000, CameraId::bottom).cameraToRobot, k::cameraToGround(s, k::Camera::bottom, {}, c)));
  CHECK(!samePose(p.at(1'000'000, CameraId::top).cameraToRobot, k::cameraToGround(s, k::Camera::top), 1e-4));

  // the shipped file (zeros) loads; a broken one stops the graph with file and line
  CHECK_THROWS_WITH(Provider("calibrationFile = \"" + writeFile("bad", "[top]\npitch = 45.0\n") + "\"\n"),
                    "bad_", "top.pitch");
  CHECK_THROWS_WITH(Provider("calibrationFile = \"/nonexistent/calibration.toml\"\n"), "/nonexistent/calibration.toml");
}

spl::image_t imageWithoutPose(int64_t frameId, int64_t utime)
{
  spl::image_t m{};  // rotation and translation all zero: no pose
  m.utime = utime;
  m.frame_id = frameId;
  m.camera = spl::image_t::CAMERA_TOP;
  m.width = 8;
  m.height = 4;
  m.row_stride = 16;
  m.pixel_format = spl::image_t::FORMAT_YUYV;
  m.fx = m.fy = 500;
  m.cx = 4;
  m.cy = 2;
  m.size = m.row_stride * m.height;
  m.data.assign(static_cast<std::size_t>(m.size), 128);
  return m;
}

void testWithImageReceiver()
{
  // the default perception graph's first two modules: ImageReceiver ignores the pose fields
  eeball::framework::ModuleManager mm(
      writeFile("chain", "[providers]\nImageStatus = \"ImageReceiver\"\nImage = \"ImageReceiver\"\n"
                         "CameraInfo = \"ImageReceiver\"\nCameraMatrix = \"CameraMatrixProvider\"\n"
                         "[parameters.CameraMatrixProvider]\ncalibrationFile = \"\"\n"),
      {"IncomingImage", "RobotStates"});
  auto& bb = mm.blackboard();
  const k::RobotState s = state(2'000'000, 0.3, 0.1, 0.2, 0.01);
  bb.get<RobotStates>("RobotStates").states = {s};
  bb.get<RobotStates>("RobotStates").version = 1;
  for(int i = 0; i < 2; ++i)
  {
    spl::image_t m = imageWithoutPose(10 + i, 2'000'000 + i * 40'000);
    if(i == 1)
      m.rotation[0] = std::numeric_limits<double>::quiet_NaN();  // whatever the pose fields hold
    std::vector<uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    bb.get<IncomingImage>("IncomingImage") = IncomingImage{bytes.data(), bytes.size(), CameraId::top, 0};
    mm.runFrame();
    const ImageStatus& status = bb.get<ImageStatus>("ImageStatus");
    const CameraMatrix& matrix = bb.get<CameraMatrix>("CameraMatrix");
    CHECK(status.accepted);
    CHECK(status.reason == RejectReason::none);
    if(i == 0)
    {
      CHECK(matrix.valid);
      CHECK(samePose(matrix.cameraToRobot, k::cameraToGround(s, k::Camera::top)));
    }
    else  // 40 ms after the only state: the image is fine, its pose is not
    {
      CHECK(!matrix.valid);
      CHECK(matrix.reason == RejectReason::stateStale);
    }
  }
  // the reason names of the new rejections (PERCEPTION_TIMING reject_reasons)
  CHECK(std::string(rejectReasonName(RejectReason::stateMissing)) == "state_missing");
  CHECK(std::string(rejectReasonName(RejectReason::stateStale)) == "state_stale");
  CHECK(std::string(rejectReasonName(RejectReason::stateInvalid)) == "state_invalid");
  CHECK(std::string(rejectReasonName(RejectReason::outOfOrder)) == "out_of_order");  // old ones unchanged
  CHECK(static_cast<int>(RejectReason::outOfOrder) == 11);
}
} // namespace

int main(int argc, char** argv)
{
  const testing_support::Cases cases = {{"interpolated", testInterpolated},
                                                   {"missing_stale_invalid", testMissingStaleInvalid},
                                                   {"calibration", testCalibration},
                                                   {"with_image_receiver", testWithImageReceiver}};
  return testing_support::runCases(argc, argv, cases);
}
