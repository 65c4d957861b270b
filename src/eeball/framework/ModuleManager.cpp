#include "eeball/framework/ModuleManager.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "eeball/framework/Stopwatch.h"

namespace eeball::framework
{
namespace
{
std::string joinNames(const std::vector<std::string>& names)
{
  std::string s;
  for(const std::string& n : names)
    s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

std::vector<std::string> registeredModuleNames()
{
  std::vector<std::string> names;
  for(const ModuleInfo& m : ModuleRegistry::instance().modules())
    names.push_back(m.name);
  std::sort(names.begin(), names.end());
  return names;
}

bool isKnownRepresentation(const std::string& rep)
{
  for(const ModuleInfo& m : ModuleRegistry::instance().modules())
    if(std::find(m.provides.begin(), m.provides.end(), rep) != m.provides.end())
      return true;
  return false;
}

void applyParameter(Module& module, const ParameterInfo& p, const std::string& file, const toml::node& node,
                    const std::string& field)
{
  switch(p.kind)
  {
    case ParameterInfo::Kind::boolean:
      p.setBoolean(module, configValue<bool>(file, node, field));
      break;
    case ParameterInfo::Kind::text:
      p.setText(module, configValue<std::string>(file, node, field));
      break;
    case ParameterInfo::Kind::integer:
      p.setInteger(module, configValue<int64_t>(file, node, field, p.hasRange, p.lo, p.hi));
      break;
    case ParameterInfo::Kind::real:
      p.setReal(module, configValue<double>(file, node, field, p.hasRange, p.lo, p.hi));
      break;
  }
}
} // namespace

ModuleManager::ModuleManager(const std::string& configPath, const std::set<std::string>& external)
  : file_(configPath)
{
  build(parseConfigFile(configPath), external);
}

ModuleManager::ModuleManager(const std::string& configPath, const toml::table& config,
                             const std::set<std::string>& external)
  : file_(configPath)
{
  build(config, external);
}

void ModuleManager::build(const toml::table& config, const std::set<std::string>& external)
{
  const toml::table* providers = config["providers"].as_table();
  if(!providers)
    throw ConfigError(file_ + ": missing table [providers] (which module provides each representation)");

  // 1. The chosen provider of every representation, checked against the registry.
  struct Choice { std::string module; std::string line; };
  std::map<std::string, Choice> choice;
  std::vector<std::string> moduleOrder;  // first appearance in the config: tie-break for the sort
  for(const auto& [key, node] : *providers)
  {
    const std::string rep(key.str());
    const std::string at = where(file_, node);
    const std::string moduleName = configValue<std::string>(file_, node, "providers." + rep);
    const ModuleInfo* info = ModuleRegistry::instance().find(moduleName);
    if(!info)
      throw ConfigError(at + ": unknown module '" + moduleName + "' chosen to provide " + rep +
                        " (known modules: " + joinNames(registeredModuleNames()) + ")");
    if(external.count(rep))
      throw ConfigError(at + ": " + rep + " is written by the process itself and cannot have a provider");
    if(std::find(info->provides.begin(), info->provides.end(), rep) == info->provides.end())
    {
      if(!isKnownRepresentation(rep))
        throw ConfigError(at + ": unknown representation '" + rep + "' (no registered module provides it)");
      throw ConfigError(at + ": module '" + moduleName + "' does not provide " + rep + " (it provides: " +
                        joinNames(info->provides) + ")");
    }
    choice[rep] = Choice{moduleName, at};
    provided_.insert(rep);
    if(std::find(moduleOrder.begin(), moduleOrder.end(), moduleName) == moduleOrder.end())
      moduleOrder.push_back(moduleName);
  }

  // 2. Every requirement of a chosen module must be provided (or external).
  for(const std::string& name : moduleOrder)
  {
    const ModuleInfo& info = *ModuleRegistry::instance().find(name);
    for(const std::string& req : info.requires_)
      if(!choice.count(req) && !external.count(req))
        throw ConfigError(file_ + ": " + req + " is required by " + name +
                          " but has no provider: add '" + req + " = \"<module>\"' to [providers]");
  }

  // 3. Topological order (Kahn's algorithm, stable in config order); a cycle is named.
  std::map<std::string, std::set<std::string>> dependsOn;  // module -> providers it needs first
  for(const std::string& name : moduleOrder)
  {
    const ModuleInfo& info = *ModuleRegistry::instance().find(name);
    for(const std::string& req : info.requires_)
      if(choice.count(req) && choice[req].module != name)
        dependsOn[name].insert(choice[req].module);
      else if(choice.count(req))
        throw ConfigError(choice[req].line + ": module '" + name + "' requires " + req + ", which it provides itself");
  }
  std::vector<std::string> sorted;
  std::set<std::string> done;
  while(sorted.size() < moduleOrder.size())
  {
    bool progress = false;
    for(const std::string& name : moduleOrder)
    {
      if(done.count(name))
        continue;
      const auto& deps = dependsOn[name];
      if(std::all_of(deps.begin(), deps.end(), [&](const std::string& d) { return done.count(d) != 0; }))
      {
        sorted.push_back(name);
        done.insert(name);
        progress = true;
        break;  // restart from the top so config order decides ties
      }
    }
    if(!progress)
    {
      // Walk unsatisfied dependencies from any remaining module until one repeats.
      std::string start;
      for(const std::string& name : moduleOrder)
        if(!done.count(name)) { start = name; break; }
      std::vector<std::string> path{start};
      for(;;)
      {
        std::string next;
        for(const std::string& d : dependsOn[path.back()])
          if(!done.count(d)) { next = d; break; }
        auto seen = std::find(path.begin(), path.end(), next);
        if(seen != path.end())
        {
          std::string cycle;
          for(auto it = seen; it != path.end(); ++it)
            cycle += *it + " -> ";
          cycle += next;
          throw ConfigError(file_ + ": cycle in the module graph: " + cycle +
                            " (each requires a representation the next one provides)");
        }
        path.push_back(next);
      }
    }
  }

  // 4. Instantiate in order, binding references to this blackboard.
  const toml::table* parameters = config["parameters"].as_table();
  if(parameters)
    for(const auto& [key, node] : *parameters)
    {
      const std::string name(key.str());
      if(!ModuleRegistry::instance().find(name))
        throw ConfigError(where(file_, node) + ": [parameters." + name + "]: unknown module (known modules: " +
                          joinNames(registeredModuleNames()) + ")");
      if(!node.is_table())
        throw ConfigError(where(file_, node) + ": parameters." + name + " must be a table");
    }

  Blackboard::Scope scope(blackboard_);
  timing_ = &blackboard_.get<FrameTiming>("FrameTiming");
  for(const std::string& name : sorted)
  {
    Instance inst;
    inst.info = ModuleRegistry::instance().find(name);
    inst.module = inst.info->create();
    for(std::size_t i = 0; i < inst.info->provides.size(); ++i)
    {
      auto c = choice.find(inst.info->provides[i]);
      if(c != choice.end() && c->second.module == name)
      {
        inst.updaters.push_back(i);
        inst.module->chosen_.push_back(inst.info->provides[i]);
        inst.setIn[inst.info->provides[i]] = c->second.line;
      }
    }
    inst.module->chosenKnown_ = true;
    if(parameters)
      if(const toml::table* own = (*parameters)[name].as_table())
        for(const auto& [pkey, pnode] : *own)
        {
          const std::string pname(pkey.str());
          auto p = std::find_if(inst.info->parameters.begin(), inst.info->parameters.end(),
                                [&](const ParameterInfo& pi) { return pi.name == pname; });
          if(p == inst.info->parameters.end())
          {
            std::vector<std::string> known;
            for(const ParameterInfo& pi : inst.info->parameters)
              known.push_back(pi.name);
            throw ConfigError(where(file_, pnode) + ": unknown parameter '" + pname + "' of module " + name +
                              " (known: " + joinNames(known) + ")");
          }
          applyParameter(*inst.module, *p, file_, pnode, name + "." + pname);
          inst.setIn[pname] = where(file_, pnode);
        }
    inst.module->init();
    instances_.push_back(std::move(inst));
  }
  timing_->moduleNames = order();
  timing_->moduleMicros.assign(instances_.size(), 0.0);
}

void ModuleManager::runFrame()
{
  Stopwatch frame;
  for(std::size_t i = 0; i < instances_.size(); ++i)
  {
    Instance& inst = instances_[i];
    Stopwatch sw;
    for(std::size_t u : inst.updaters)
      inst.info->updaters[u](*inst.module, blackboard_);
    timing_->moduleMicros[i] = sw.elapsedMicros();
  }
  timing_->totalMicros = frame.elapsedMicros();
}

std::vector<std::string> ModuleManager::order() const
{
  std::vector<std::string> names;
  for(const Instance& inst : instances_)
    names.push_back(inst.info->name);
  return names;
}

std::string ModuleManager::describe() const
{
  std::ostringstream s;
  s << "module graph from " << file_ << " (execution order):\n";
  // the layers under and over the file (extends, location, robot), when it is a file
  std::vector<std::string> layers;
  try
  {
    layers = configLayers(file_);
  }
  catch(const std::exception&)
  {
  }
  if(layers.size() > 1)
  {
    s << "  layers, lowest first (each value names the file that set it):\n";
    for(const std::string& l : layers)
      s << "    " << l << "\n";
  }
  for(const Instance& inst : instances_)
  {
    std::vector<std::string> provided;
    for(std::size_t u : inst.updaters)
      provided.push_back(inst.info->provides[u]);
    s << "  " << inst.info->name << "\n"
      << "      requires: " << joinNames(inst.info->requires_) << "\n";
    if(!inst.info->uses.empty())
      s << "      uses:     " << joinNames(inst.info->uses) << "\n";
    s << "      provides: " << joinNames(provided) << "\n";
    for(const std::string& rep : provided)
      if(auto at = inst.setIn.find(rep); at != inst.setIn.end())
        s << "      provider of " << rep << " set in " << at->second << "\n";
    for(const ParameterInfo& p : inst.info->parameters)
    {
      s << "      param " << p.name << " = " << p.show(*inst.module) << "  (" << p.type << ", default "
        << p.defaultText << ")";
      if(auto at = inst.setIn.find(p.name); at != inst.setIn.end())
        s << "  set in " << at->second;
      s << "\n";
    }
  }
  return s.str();
}
} // namespace eeball::framework
