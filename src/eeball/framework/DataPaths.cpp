#include "eeball/framework/DataPaths.h"

#include <cstdlib>
#include <stdexcept>
#include <system_error>

namespace eeball::framework
{
namespace fs = std::filesystem;

fs::path dataRoot()
{
  if(const char* env = std::getenv("EEBALL_DATA_DIR"); env && *env)
  {
    if(!fs::is_directory(env))
      throw std::runtime_error(std::string("EEBALL_DATA_DIR=") + env + " is not a directory");
    return fs::path(env);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if(!ec)
  {
    const fs::path installed = exe.parent_path().parent_path() / EEBALL_INSTALL_DATADIR_RELATIVE;
    if(fs::is_directory(installed / "config"))
      return installed;
  }
  const fs::path source = EEBALL_SOURCE_DATA_DIR;
  if(fs::is_directory(source / "config"))
    return source;
  throw std::runtime_error("no eeball data directory: set EEBALL_DATA_DIR to a folder holding config/ "
                           "(installed: <prefix>/" EEBALL_INSTALL_DATADIR_RELATIVE ")");
}

std::string dataPath(const std::string& path)
{
  if(path.empty() || fs::path(path).is_absolute())
    return path;
  return (dataRoot() / path).string();
}
} // namespace eeball::framework
