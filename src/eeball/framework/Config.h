#pragma once
// Reading the per-process configuration files (TOML). Every problem becomes a
// ConfigError whose message names the file, the line and what was expected.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <toml++/toml.h>

namespace eeball::framework
{
class ConfigError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// "file:line:column" of a node, or just "file" when the node has no source.
std::string where(const std::string& file, const toml::node& node);
std::string where(const std::string& file, const toml::source_region& region);

/// Shortest round-trip text of a number ("0.5", "1e-06").
std::string formatNumber(double value);

/// Parses a TOML file with its layers (configLayers), each layer's keys replacing the ones below it
/// (tables are merged key by key); every node keeps the file and line it came from, so where() names
/// the file that set a value. Syntax errors and unreadable files become ConfigError.
toml::table parseConfigFile(const std::string& path);

/// The robot and the location whose files override the base configuration (docs/configuration.md).
/// Empty: none. A process sets them once at start from --robot / --location; without that they are
/// $EEBALL_ROBOT and $EEBALL_LOCATION.
struct ConfigOverlays
{
  std::string robot, location;
};
/// Sets the overlays; throws ConfigError for a name that is not a plain file name or that has no
/// folder config/robots/<robot> or config/locations/<location> under the data root.
void setConfigOverlays(const ConfigOverlays& overlays);
const ConfigOverlays& configOverlays();

/// The files parseConfigFile(path) reads, lowest first: the `extends = "FILE"` chain of path (FILE
/// relative to the including file's folder), path itself, then for a file under <data root>/config/
/// at relative path P: config/locations/<location>/P and config/robots/<robot>/P where they exist.
std::vector<std::string> configLayers(const std::string& path);
/// Parses TOML text (path only names it in messages). Non-ASCII characters are
/// accepted only in comments and strings: toml++ 3.3 reaches undefined behaviour
/// on some of them elsewhere (found by fuzz/config_fuzz).
toml::table parseConfigText(std::string_view text, const std::string& path);

/// Converts a TOML value to T (int, float, double, bool, std::string), checking
/// the type and, for numbers with hasRange, the range [lo, hi].
template<typename T>
T configValue(const std::string& file, const toml::node& node, const std::string& field,
              bool hasRange = false, double lo = 0.0, double hi = 0.0)
{
  const std::string at = where(file, node) + ": " + field;
  if constexpr(std::is_same_v<T, bool>)
  {
    if(auto v = node.value_exact<bool>())
      return *v;
    throw ConfigError(at + " must be true or false");
  }
  else if constexpr(std::is_same_v<T, std::string>)
  {
    if(auto v = node.value_exact<std::string>())
      return *v;
    throw ConfigError(at + " must be a string");
  }
  else if constexpr(std::is_integral_v<T>)
  {
    auto v = node.value_exact<int64_t>();
    if(!v)
      throw ConfigError(at + " must be an integer");
    const double lim_lo = hasRange ? lo : static_cast<double>(std::numeric_limits<T>::min());
    const double lim_hi = hasRange ? hi : static_cast<double>(std::numeric_limits<T>::max());
    if(static_cast<double>(*v) < lim_lo || static_cast<double>(*v) > lim_hi)
      throw ConfigError(at + " must be in [" + std::to_string(static_cast<long long>(lim_lo)) + ", " +
                        std::to_string(static_cast<long long>(lim_hi)) + "], got " + std::to_string(*v));
    return static_cast<T>(*v);
  }
  else
  {
    static_assert(std::is_floating_point_v<T>, "parameter type must be int, float, double, bool or std::string");
    double d;
    if(auto f = node.value_exact<double>())
      d = *f;
    else if(auto i = node.value_exact<int64_t>())
      d = static_cast<double>(*i);
    else
      throw ConfigError(at + " must be a number");
    if(!std::isfinite(d))
      throw ConfigError(at + " must be finite");
    if(hasRange && (d < lo || d > hi))
      throw ConfigError(at + " must be in [" + formatNumber(lo) + ", " +
                        formatNumber(hi) + "], got " + formatNumber(d));
    return static_cast<T>(d);
  }
}
} // namespace eeball::framework
