// The one translation unit that compiles toml++ (TOML_HEADER_ONLY=0 elsewhere).
#define TOML_IMPLEMENTATION
#include "framework/Config.h"

#include <fstream>
#include <sstream>

namespace framework
{
std::string where(const std::string& file, const toml::source_region& region)
{
  if(!region.begin)
    return file;
  return file + ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
}

std::string where(const std::string& file, const toml::node& node)
{
  return where(file, node.source());
}

std::string formatNumber(double value)
{
  std::ostringstream s;
  s.precision(15);
  s << value;
  return s.str();
}

toml::table parseConfigFile(const std::string& path)
{
  std::ifstream in(path);
  if(!in)
    throw ConfigError(path + ": cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  try
  {
    return toml::parse(text.str(), path);
  }
  catch(const toml::parse_error& e)
  {
    throw ConfigError(where(path, e.source()) + ": syntax error: " + std::string(e.description()));
  }
}
} // namespace framework
