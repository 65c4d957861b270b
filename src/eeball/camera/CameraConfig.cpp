#include "eeball/camera/CameraConfig.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "eeball/framework/Config.h"

namespace eeball::camera
{
using eeball::framework::ConfigError;
using eeball::framework::configValue;
using eeball::framework::where;

Intrinsics Intrinsics::scaledTo(int w, int h) const
{
  Intrinsics r = *this;
  const double sx = double(w) / double(width), sy = double(h) / double(height);
  r.width = w;
  r.height = h;
  r.fx = fx * sx;
  r.cx = cx * sx;
  r.fy = fy * sy;
  r.cy = cy * sy;
  return r;
}

Intrinsics fromOpeningAngles(int width, int height, double horizontalDeg, double verticalDeg)
{
  constexpr double degToRad = M_PI / 180.0;
  Intrinsics r;
  r.width = width;
  r.height = height;
  r.fx = (width / 2.0) / std::tan(horizontalDeg / 2.0 * degToRad);
  r.fy = (height / 2.0) / std::tan(verticalDeg / 2.0 * degToRad);
  r.cx = width / 2.0;
  r.cy = height / 2.0;
  return r;
}

namespace
{
class Section
{
public:
  Section(const std::string& file, const toml::table& root, const std::string& name, bool required)
    : file_(file), name_(name)
  {
    const toml::node* n = root.get(name);
    if(n && !n->is_table())
      throw ConfigError(where(file, *n) + ": " + name + " must be a table [" + name + "]");
    table_ = n ? n->as_table() : nullptr;
    if(!table_ && required)
      throw ConfigError(file + ": missing table [" + name + "]");
  }
  template<typename T> T get(const std::string& key, T fallback, bool required, double lo = 0, double hi = 0,
                             bool ranged = false)
  {
    known_.insert(key);
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    if(!n)
    {
      if(required)
        throw ConfigError(file_ + ": missing " + name_ + "." + key);
      return fallback;
    }
    return configValue<T>(file_, *n, name_ + "." + key, ranged, lo, hi);
  }
  void rejectUnknown() const
  {
    if(!table_)
      return;
    for(const auto& [key, node] : *table_)
      if(!known_.count(std::string(key.str())))
        throw ConfigError(where(file_, node) + ": unknown setting " + name_ + "." + std::string(key.str()));
  }

private:
  std::string file_, name_;
  const toml::table* table_ = nullptr;
  std::set<std::string> known_;
};
} // namespace

CameraConfig loadCameraConfig(const std::string& path)
{
  CameraConfig c;
  c.file = path;
  const toml::table root = eeball::framework::parseConfigFile(path);
  for(const auto& [key, node] : root)
  {
    const std::string k(key.str());
    if(k != "intrinsics" && k != "device" && k != "controls")
      throw ConfigError(where(path, node) + ": unknown table or key '" + k + "' (expected [intrinsics], [device], [controls])");
  }

  Section in(path, root, "intrinsics", true);
  Intrinsics& i = c.intrinsics;
  i.width = in.get<int>("width", 640, true, 2, 100000, true);
  i.height = in.get<int>("height", 480, true, 1, 100000, true);
  i.fx = in.get<double>("fx", 0, true, 1.0, 1e5, true);
  i.fy = in.get<double>("fy", 0, true, 1.0, 1e5, true);
  i.cx = in.get<double>("cx", 0, true, 0.0, double(i.width), true);
  i.cy = in.get<double>("cy", 0, true, 0.0, double(i.height), true);
  in.rejectUnknown();

  Section dev(path, root, "device", false);
  V4l2Settings& d = c.device;
  d.path = dev.get<std::string>("path", d.path, false);
  d.width = dev.get<int>("width", d.width, false, 2, 8192, true);
  d.height = dev.get<int>("height", d.height, false, 1, 8192, true);
  if(d.width % 2)
    throw ConfigError(path + ": device.width must be even (YUYV), got " + std::to_string(d.width));
  d.fps = dev.get<int>("fps", d.fps, false, 1, 240, true);
  d.buffers = dev.get<int>("buffers", d.buffers, false, 2, 32, true);
  d.timeoutMs = dev.get<int>("timeout_ms", d.timeoutMs, false, 10, 60000, true);
  d.acceptOtherSize = dev.get<bool>("accept_other_size", d.acceptOtherSize, false);
  d.backoffMinUs = int64_t(dev.get<int>("reopen_backoff_min_ms", int(d.backoffMinUs / 1000), false, 1, 60000, true)) * 1000;
  d.backoffMaxUs = int64_t(dev.get<int>("reopen_backoff_max_ms", int(d.backoffMaxUs / 1000), false, 1, 600000, true)) * 1000;
  if(d.backoffMaxUs < d.backoffMinUs)
    throw ConfigError(path + ": device.reopen_backoff_max_ms must be >= device.reopen_backoff_min_ms");
  dev.rejectUnknown();

  if(const toml::node* n = root.get("controls"))
  {
    const toml::table* t = n->as_table();
    if(!t)
      throw ConfigError(where(path, *n) + ": controls must be a table [controls]");
    std::vector<std::pair<std::string, int64_t>> autos, rest;
    for(const auto& [key, node] : *t)
    {
      const std::string name = normalizeControlName(std::string(key.str()));  // "Exposure, Auto" works too
      int64_t value;
      if(auto b = node.value_exact<bool>())
        value = *b ? 1 : 0;
      else if(auto v = node.value_exact<int64_t>())
        value = *v;
      else
        throw ConfigError(where(path, node) + ": controls." + name + " must be an integer or true/false");
      if(value < INT32_MIN || value > INT32_MAX)
        throw ConfigError(where(path, node) + ": controls." + name + " does not fit a V4L2 control (32 bits)");
      (name.find("auto") != std::string::npos ? autos : rest).emplace_back(name, value);
    }
    std::sort(autos.begin(), autos.end());  // by normalized name (TOML keys may be labels)
    std::sort(rest.begin(), rest.end());
    d.controls = autos;
    d.controls.insert(d.controls.end(), rest.begin(), rest.end());
    for(std::size_t a = 0; a < d.controls.size(); ++a)
      for(std::size_t b = a + 1; b < d.controls.size(); ++b)
        if(d.controls[a].first == d.controls[b].first)
          throw ConfigError(where(path, *n) + ": control '" + d.controls[a].first + "' is given twice");
  }
  return c;
}
} // namespace eeball::camera
