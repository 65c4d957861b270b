#pragma once
// The [process] table of a process's config file: named settings with types,
// checked like module parameters (unknown keys and wrong types are errors).
#include <set>
#include <string>

#include "eeball/framework/Config.h"

namespace eeball::processes
{
class ProcessSection
{
public:
  ProcessSection(const std::string& file, const toml::table& config) : file_(file)
  {
    table_ = config["process"].as_table();
    if(!table_)
      throw eeball::framework::ConfigError(file + ": missing table [process]");
  }
  template<typename T> T get(const std::string& key, T fallback, bool hasRange = false, double lo = 0, double hi = 0)
  {
    known_.insert(key);
    if(const toml::node* n = table_->get(key))
      return eeball::framework::configValue<T>(file_, *n, "process." + key, hasRange, lo, hi);
    return fallback;
  }
  /// Call after every get(): a key nobody asked for is a typo.
  void rejectUnknownKeys() const
  {
    for(const auto& [key, node] : *table_)
      if(!known_.count(std::string(key.str())))
        throw eeball::framework::ConfigError(eeball::framework::where(file_, node) + ": unknown setting process." +
                                     std::string(key.str()));
  }
private:
  std::string file_;
  const toml::table* table_ = nullptr;
  std::set<std::string> known_;
};
} // namespace eeball::processes
