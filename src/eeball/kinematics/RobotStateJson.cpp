#include "eeball/kinematics/RobotStateJson.h"

#include <cmath>
#include <stdexcept>

namespace eeball::kinematics
{
namespace
{
double number(const nlohmann::json& j, const std::string& what)
{
  if(!j.is_number())
    throw std::runtime_error(what + " must be a number");
  const double v = j.get<double>();
  if(!std::isfinite(v))
    throw std::runtime_error(what + " must be finite");
  return v;
}
} // namespace

RobotState robotStateFromJson(const nlohmann::json& j, const std::string& where)
{
  if(!j.is_object())
    throw std::runtime_error(where + " must be an object");
  RobotState s;
  for(const auto& [key, value] : j.items())
  {
    if(key == "utime")
    {
      if(!value.is_number_integer())
        throw std::runtime_error(where + ": utime must be an integer");
      s.utime = value.get<int64_t>();
    }
    else if(key == "joints")
    {
      if(!value.is_object())
        throw std::runtime_error(where + ": joints must be an object of joint name: radians");
      for(const auto& [name, angle] : value.items())
      {
        int joint;
        if(!jointFromName(name, joint))
          throw std::runtime_error(where + ": unknown joint \"" + name +
                                   "\" (NAO names: HeadYaw, HeadPitch, LHipYawPitch, ...; RHipYawPitch is LHipYawPitch)");
        s.joints[std::size_t(joint)] = number(angle, where + ": joints." + name);
      }
    }
    else if(key == "imu")
    {
      if(!value.is_object())
        throw std::runtime_error(where + ": imu must be an object");
      for(const auto& [name, v] : value.items())
        if(name == "roll")
          s.torsoRoll = number(v, where + ": imu.roll");
        else if(name == "pitch")
          s.torsoPitch = number(v, where + ": imu.pitch");
        else
          throw std::runtime_error(where + ": imu." + name + " unknown (expected roll, pitch)");
    }
    else if(key == "support")
    {
      const std::string v = value.is_string() ? value.get<std::string>() : "";
      if(v == "left")
        s.support = Support::left;
      else if(v == "right")
        s.support = Support::right;
      else if(v == "both")
        s.support = Support::both;
      else
        throw std::runtime_error(where + ": support must be \"left\", \"right\" or \"both\"");
    }
    else
      throw std::runtime_error(where + ": unknown key \"" + key + "\" (expected utime, joints, imu, support)");
  }
  return s;
}
} // namespace eeball::kinematics
