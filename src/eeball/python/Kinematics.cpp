// eeball.native: the NAO V6 kinematics (camera poses from a robot state) and the ROBOT_STATE decoder.
#include <array>
#include <optional>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "Arrays.h"
#include "Bindings.h"
#include "Json.h"
#include "eeball/infrastructure/RobotStateReceiver.h"
#include "eeball/kinematics/CameraCalibrationFile.h"
#include "eeball/kinematics/NaoKinematics.h"
#include "eeball/kinematics/RobotStateJson.h"

namespace eeball::python
{
using namespace pybind11::literals;
namespace k = eeball::kinematics;

namespace
{
k::Support supportOf(const std::string& s)
{
  if(s == "left")
    return k::Support::left;
  if(s == "right")
    return k::Support::right;
  if(s == "both")
    return k::Support::both;
  throw py::value_error("support must be left, right or both, got '" + s + "'");
}

const char* supportName(k::Support s)
{
  return s == k::Support::left ? "left" : s == k::Support::right ? "right" : "both";
}

k::Camera cameraOf(const py::handle& c)
{
  if(py::isinstance<py::str>(c))
  {
    const std::string s = c.cast<std::string>();
    if(s == "top")
      return k::Camera::top;
    if(s == "bottom")
      return k::Camera::bottom;
  }
  else if(py::isinstance<py::int_>(c))
  {
    const long v = c.cast<long>();
    if(v == 0 || v == 1)
      return v == 0 ? k::Camera::top : k::Camera::bottom;
  }
  throw py::value_error("camera must be 'top', 'bottom', 0 or 1, got " + std::string(py::repr(c)));
}

k::RobotState makeState(const py::object& joints, double torsoRoll, double torsoPitch, const std::string& support,
                        std::int64_t utime, const py::object& odometry)
{
  k::RobotState s;
  s.utime = utime;
  s.torsoRoll = torsoRoll;
  s.torsoPitch = torsoPitch;
  s.support = supportOf(support);
  if(!joints.is_none())
  {
    const auto j = doubleArray(joints, "joints");
    requireShape(j, {k::numJoints}, "joints", "(25,): LoLA order (messages/robot_state_t.lcm)");
    for(int i = 0; i < k::numJoints; ++i)
      s.joints[std::size_t(i)] = j.at(i);
  }
  if(!odometry.is_none())
  {
    const auto o = doubleArray(odometry, "odometry");
    requireShape(o, {3}, "odometry", "(3,): x (m), y (m), rotation (rad)");
    s.odometry = Eigen::Vector3d(o.at(0), o.at(1), o.at(2));
  }
  return s;
}

py::tuple pose(const Eigen::Isometry3d& p)
{
  const Eigen::Matrix3d r = p.linear();
  const Eigen::Vector3d t = p.translation();
  return py::make_tuple(r, t);
}
} // namespace

void bindKinematics(py::module_& m)
{
  m.attr("JOINT_NAMES") = [] {
    py::list names;
    for(int j = 0; j < k::numJoints; ++j)
      names.append(k::jointName(j));
    return py::tuple(names);
  }();

  py::class_<k::RobotState>(m, "RobotState", "One measured robot state (robot_state_t): joints in LoLA order (rad), "
                                             "IMU roll and pitch, support foot, odometry.")
      .def(py::init(&makeState), "joints"_a = py::none(), "torso_roll"_a = 0.0, "torso_pitch"_a = 0.0,
           "support"_a = "both", "utime"_a = 0, "odometry"_a = py::none())
      .def_static("from_json", [](const py::handle& obj) { return k::robotStateFromJson(toJson(obj), "robot state"); },
                  "state"_a,
                  "The JSON form of camera_matrix --state and the camera sidecars: {\"joints\": {\"HeadPitch\": 0.3, "
                  "...}, \"imu\": {\"roll\": 0, \"pitch\": 0}, \"support\": \"both\", \"utime\": 0}")
      .def_static("decode", [](const py::bytes& data) {
             const std::string bytes = data;
             spl::robot_state_t msg;
             std::string detail;
             if(!eeball::infrastructure::RobotStateReceiver::decode(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                                                   bytes.size(), msg, detail))
               throw py::value_error("ROBOT_STATE: " + detail);
             const k::RobotState s = eeball::infrastructure::RobotStateReceiver::toRobotState(msg);
             using Check = eeball::infrastructure::RobotStateReceiver::Check;
             if(eeball::infrastructure::RobotStateReceiver::check(s, &detail) == Check::implausible)
               throw py::value_error("ROBOT_STATE: implausible: " + detail);
             return s;
           }, "data"_a, "One ROBOT_STATE message (encoded robot_state_t) by the processes' decoder and rule: ValueError "
                        "for one that does not decode or is implausible (utime <= 0, odometry beyond 10 km); a state "
                        "with NaN or infinity is returned, finite() False: no process uses its values")
      .def_readwrite("utime", &k::RobotState::utime)
      .def_property("joints", [](const k::RobotState& s) {
             py::array_t<double> a(k::numJoints);
             for(int i = 0; i < k::numJoints; ++i)
               a.mutable_at(i) = s.joints[std::size_t(i)];
             return a;
           }, [](k::RobotState& s, const py::handle& v) {
             const auto j = doubleArray(v, "joints");
             requireShape(j, {k::numJoints}, "joints", "(25,)");
             for(int i = 0; i < k::numJoints; ++i)
               s.joints[std::size_t(i)] = j.at(i);
           })
      .def_readwrite("torso_roll", &k::RobotState::torsoRoll)
      .def_readwrite("torso_pitch", &k::RobotState::torsoPitch)
      .def_property("support", [](const k::RobotState& s) { return std::string(supportName(s.support)); },
                    [](k::RobotState& s, const std::string& v) { s.support = supportOf(v); })
      .def_property("odometry", [](const k::RobotState& s) { return Eigen::Vector3d(s.odometry); },
                    [](k::RobotState& s, const Eigen::Vector3d& v) { s.odometry = v; })
      .def("finite", &k::RobotState::finite, "joints, IMU angles and odometry are all finite");

  py::class_<k::CameraCalibration>(m, "CameraCalibration",
                                   "Per-robot corrections, radians: camera roll/pitch/yaw [top, bottom], body roll/pitch.")
      .def(py::init<>())
      .def_static("load", &k::loadCameraCalibration, "path"_a, "config/robot/calibration.toml (degrees in the file)")
      .def_property("camera_roll", [](const k::CameraCalibration& c) { return std::array<double, 2>{c.cameraRoll[0], c.cameraRoll[1]}; },
                    [](k::CameraCalibration& c, std::array<double, 2> v) { c.cameraRoll[0] = v[0]; c.cameraRoll[1] = v[1]; })
      .def_property("camera_pitch", [](const k::CameraCalibration& c) { return std::array<double, 2>{c.cameraPitch[0], c.cameraPitch[1]}; },
                    [](k::CameraCalibration& c, std::array<double, 2> v) { c.cameraPitch[0] = v[0]; c.cameraPitch[1] = v[1]; })
      .def_property("camera_yaw", [](const k::CameraCalibration& c) { return std::array<double, 2>{c.cameraYaw[0], c.cameraYaw[1]}; },
                    [](k::CameraCalibration& c, std::array<double, 2> v) { c.cameraYaw[0] = v[0]; c.cameraYaw[1] = v[1]; })
      .def_readwrite("body_roll", &k::CameraCalibration::bodyRoll)
      .def_readwrite("body_pitch", &k::CameraCalibration::bodyPitch);

  m.def("camera_to_ground", [](const k::RobotState& s, const py::handle& camera, std::optional<k::CameraCalibration> c) {
          return pose(k::cameraToGround(s, cameraOf(camera), k::NaoDimensions{}, c.value_or(k::CameraCalibration{})));
        }, "state"_a, "camera"_a, "calibration"_a = py::none(),
        "camera -> robot ground frame of 'top' or 'bottom' (what image_t.rotation/translation carry): "
        "(rotation (3, 3), translation (3,) m)");
  m.def("torso_to_ground", [](const k::RobotState& s, std::optional<k::CameraCalibration> c) {
          return pose(k::torsoToGround(s, k::NaoDimensions{}, c.value_or(k::CameraCalibration{})));
        }, "state"_a, "calibration"_a = py::none(), "The torso in the robot ground frame: (rotation, translation)");
}
} // namespace eeball::python
