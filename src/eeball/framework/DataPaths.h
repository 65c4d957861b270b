#pragma once
// Where a program finds its default config files and the shipped models, so that
// neither depends on the current directory:
//   1. $EEBALL_DATA_DIR, if set (a team's own config tree);
//   2. <directory of the executable>/../share/eeball (an installed prefix);
//   3. the source tree the binary was built from (build/bin/*).
// The data root holds config/ (process configs, config/models/*.eenn, ...).
#include <filesystem>
#include <string>

namespace eeball::framework
{
/// The data root by the rules above; throws std::runtime_error when none of them exists.
std::filesystem::path dataRoot();

/// A path from a config file or a default: absolute paths are returned as they are, relative
/// ones are taken relative to dataRoot().
std::string dataPath(const std::string& path);
} // namespace eeball::framework
