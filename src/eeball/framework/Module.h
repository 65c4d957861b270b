#pragma once
// Module declarations in the style of the Nao Devils / B-Human frameworks.
//
//   MODULE(BallPerceptor,
//     REQUIRES(Image),              // must be provided earlier in the same frame
//     USES(BallModel),              // read whatever value it has (previous frame); no ordering edge
//     PROVIDES(BallPercept),        // the module implements update(BallPercept&)
//     PARAMETER(float, minConfidence, 0.5f, 0.f, 1.f),  // type, name, default[, min, max]
//     PARAMETER(bool, publishDebug, true),
//     LOADS_PARAMETERS(BallPerceptorParams, parameters));  // every field BallPerceptorParams::visit names

//   class BallPerceptor : public BallPerceptorBase { void update(BallPercept& p) override; };
//   MAKE_MODULE(BallPerceptor)      // in the .cpp: registers it with the ModuleRegistry
//
// Inside the module a required or used representation X is the const reference
// theX; parameters are plain members. Parameter values come from the process's
// config file ([parameters.<Module>]); the defaults in the declaration apply
// otherwise. init() runs once after the parameters are set.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "eeball/framework/Blackboard.h"

namespace eeball::framework
{
class ModuleManager;

class Module
{
public:
  virtual ~Module() = default;
  /// Called once after construction and parameter loading.
  virtual void init() {}

  /// Whether the config chose this module to provide the representation (known from init() on;
  /// a module that no ModuleManager built counts as providing everything it declares). Lets a
  /// module skip work that only feeds a representation another module provides.
  bool chosenToProvide(const std::string& representation) const
  {
    if(!chosenKnown_)
      return true;
    for(const std::string& r : chosen_)
      if(r == representation)
        return true;
    return false;
  }

private:
  friend class ModuleManager;
  std::vector<std::string> chosen_;
  bool chosenKnown_ = false;
};

struct ParameterInfo
{
  enum class Kind { integer, real, boolean, text };
  std::string name;
  std::string type;         ///< as written in the declaration
  std::string defaultText;  ///< the default, as written in the declaration
  Kind kind = Kind::integer;
  bool hasRange = false;
  double lo = 0.0;
  double hi = 0.0;
  std::function<void(Module&, int64_t)> setInteger;
  std::function<void(Module&, double)> setReal;
  std::function<void(Module&, bool)> setBoolean;
  std::function<void(Module&, const std::string&)> setText;
  std::function<std::string(Module&)> show;  ///< current value as text
};

struct ModuleInfo
{
  using Updater = std::function<void(Module&, Blackboard&)>;
  std::string name;
  std::vector<std::string> requires_;  ///< representation names, in declaration order
  std::vector<std::string> uses;
  std::vector<std::string> provides;
  std::vector<Updater> updaters;       ///< one per entry of provides, same order
  std::vector<ParameterInfo> parameters;
  std::function<std::unique_ptr<Module>()> create;  ///< needs a current Blackboard
};

class ModuleRegistry
{
public:
  static ModuleRegistry& instance()
  {
    static ModuleRegistry registry;
    return registry;
  }
  void add(ModuleInfo info) { modules_.push_back(std::move(info)); }
  const ModuleInfo* find(const std::string& name) const
  {
    for(const ModuleInfo& m : modules_)
      if(m.name == name)
        return &m;
    return nullptr;
  }
  const std::vector<ModuleInfo>& modules() const { return modules_; }
private:
  std::vector<ModuleInfo> modules_;
};

template<typename T, typename Accessor>
ParameterInfo makeParameter(const char* name, const char* type, const char* defaultText, Accessor access)
{
  ParameterInfo p;
  p.name = name;
  p.type = type;
  p.defaultText = defaultText;
  if constexpr(std::is_same_v<T, bool>)
  {
    p.kind = ParameterInfo::Kind::boolean;
    p.setBoolean = [access](Module& m, bool v) { access(m) = v; };
    p.show = [access](Module& m) { return std::string(access(m) ? "true" : "false"); };
  }
  else if constexpr(std::is_same_v<T, std::string>)
  {
    p.kind = ParameterInfo::Kind::text;
    p.setText = [access](Module& m, const std::string& v) { access(m) = v; };
    p.show = [access](Module& m) { return "\"" + access(m) + "\""; };
  }
  else if constexpr(std::is_integral_v<T>)
  {
    p.kind = ParameterInfo::Kind::integer;
    p.hasRange = true;
    p.lo = static_cast<double>(std::numeric_limits<T>::lowest());
    p.hi = static_cast<double>(std::numeric_limits<T>::max());
    p.setInteger = [access](Module& m, int64_t v) { access(m) = static_cast<T>(v); };
    p.show = [access](Module& m) { return std::to_string(access(m)); };
  }
  else
  {
    static_assert(std::is_floating_point_v<T>, "PARAMETER type must be an integer, float, double, bool or std::string");
    p.kind = ParameterInfo::Kind::real;
    p.setReal = [access](Module& m, double v) { access(m) = static_cast<T>(v); };
    p.show = [access](Module& m) { std::ostringstream s; s << access(m); return s.str(); };
  }
  return p;
}

template<typename T, typename Accessor>
ParameterInfo makeParameter(const char* name, const char* type, const char* defaultText, Accessor access,
                            double lo, double hi)
{
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "only numeric parameters have a range");
  ParameterInfo p = makeParameter<T>(name, type, defaultText, access);
  p.hasRange = true;
  p.lo = lo;
  p.hi = hi;
  return p;
}

template<typename T> const char* parameterTypeName()
{
  if constexpr(std::is_same_v<T, bool>) return "bool";
  else if constexpr(std::is_same_v<T, int>) return "int";
  else if constexpr(std::is_same_v<T, float>) return "float";
  else if constexpr(std::is_same_v<T, double>) return "double";
  else if constexpr(std::is_same_v<T, std::string>) return "std::string";
  else return "integer";
}

/// LOADS_PARAMETERS(Params, member): every field that Params::visit names becomes a parameter of
/// the module, with the struct's default and the range given to visit. The struct (beside the
/// algorithm it configures) is then the only place a parameter is declared.
/// visit(v) calls v("name", field) or v("name", field, lo, hi) for each field.
template<typename Params, typename Access>
void addParameters(std::vector<ParameterInfo>& out, Access access)
{
  Params defaults;
  defaults.visit([&](const char* name, auto& field, auto... range) {
    using T = std::remove_reference_t<decltype(field)>;
    const std::string key = name;
    // the field of this module's struct with this name (only used while loading the config)
    auto fieldOf = [access, key](Module& m) -> T& {
      T* found = nullptr;
      access(m).visit([&](const char* n, auto& f, auto...) {
        if constexpr(std::is_same_v<std::remove_reference_t<decltype(f)>, T>)
          if(key == n)
            found = &f;
      });
      return *found;
    };
    ParameterInfo p = makeParameter<T>(name, parameterTypeName<T>(), "", fieldOf, static_cast<double>(range)...);
    std::ostringstream text;
    if constexpr(std::is_same_v<T, bool>)
      text << (field ? "true" : "false");
    else if constexpr(std::is_same_v<T, std::string>)
      text << '"' << field << '"';
    else
      text << field;
    p.defaultText = text.str();
    out.push_back(std::move(p));
  });
}

/// Registers a module type at static-initialisation time (see MAKE_MODULE).
template<typename M> struct ModuleRegistration
{
  ModuleRegistration()
  {
    ModuleInfo info = M::moduleInfo();
    info.create = [] { return std::unique_ptr<Module>(new M()); };
    ModuleRegistry::instance().add(std::move(info));
  }
};
} // namespace eeball::framework

// ---------------------------------------------------------------------------
// Macro machinery: a FOR_EACH over the entries of MODULE(...). Each entry's
// first token (REQUIRES, USES, PROVIDES, PARAMETER, LOADS_PARAMETERS) is pasted onto a prefix,
// which selects what the entry contributes to each part of the base class.
// ---------------------------------------------------------------------------
#define FW_PARENS ()
#define FW_EXPAND(...) FW_EXPAND3(FW_EXPAND3(FW_EXPAND3(FW_EXPAND3(__VA_ARGS__))))
#define FW_EXPAND3(...) FW_EXPAND2(FW_EXPAND2(FW_EXPAND2(FW_EXPAND2(__VA_ARGS__))))
#define FW_EXPAND2(...) FW_EXPAND1(FW_EXPAND1(FW_EXPAND1(FW_EXPAND1(__VA_ARGS__))))
#define FW_EXPAND1(...) __VA_ARGS__
#define FW_FOR_EACH(macro, ...) __VA_OPT__(FW_EXPAND(FW_FOR_EACH_HELPER(macro, __VA_ARGS__)))
#define FW_FOR_EACH_HELPER(macro, entry, ...) macro(entry) __VA_OPT__(FW_FOR_EACH_AGAIN FW_PARENS(macro, __VA_ARGS__))
#define FW_FOR_EACH_AGAIN() FW_FOR_EACH_HELPER

// members of the base class
#define FW_MEMBER(entry) FW_MEMBER_##entry
#define FW_MEMBER_REQUIRES(Rep) const Rep& the##Rep = ::eeball::framework::Blackboard::current().get<Rep>(#Rep);
#define FW_MEMBER_USES(Rep) const Rep& the##Rep = ::eeball::framework::Blackboard::current().get<Rep>(#Rep);
#define FW_MEMBER_PROVIDES(Rep) virtual void update(Rep& the##Rep) = 0;
#define FW_MEMBER_PARAMETER(type, name, def, ...) type name = def;
#define FW_MEMBER_LOADS_PARAMETERS(Params, name) Params name;

// description for the ModuleManager
#define FW_INFO(entry) FW_INFO_##entry
#define FW_INFO_REQUIRES(Rep) info.requires_.push_back(#Rep);
#define FW_INFO_USES(Rep) info.uses.push_back(#Rep);
#define FW_INFO_PROVIDES(Rep)                                                        \
  info.provides.push_back(#Rep);                                                     \
  info.updaters.push_back([](::eeball::framework::Module& m, ::eeball::framework::Blackboard& bb) {  \
    static_cast<Self&>(m).update(bb.get<Rep>(#Rep));                                 \
  });
#define FW_INFO_PARAMETER(type, name, def, ...)                                      \
  info.parameters.push_back(::eeball::framework::makeParameter<type>(                       \
      #name, #type, #def, [](::eeball::framework::Module& m) -> type& { return static_cast<Self&>(m).name; } \
      __VA_OPT__(, __VA_ARGS__)));

#define FW_INFO_LOADS_PARAMETERS(Params, name)                                       \
  ::eeball::framework::addParameters<Params>(                                        \
      info.parameters, [](::eeball::framework::Module& m) -> Params& { return static_cast<Self&>(m).name; });

#define MODULE(Name, ...)                                              \
  class Name##Base : public ::eeball::framework::Module                        \
  {                                                                    \
    using Self = Name##Base;                                           \
  public:                                                              \
    static ::eeball::framework::ModuleInfo moduleInfo()                        \
    {                                                                  \
      ::eeball::framework::ModuleInfo info;                                    \
      info.name = #Name;                                               \
      FW_FOR_EACH(FW_INFO, __VA_ARGS__)                                \
      return info;                                                     \
    }                                                                  \
  protected:                                                           \
    FW_FOR_EACH(FW_MEMBER, __VA_ARGS__)                                \
  }

#define MAKE_MODULE(Name) \
  static ::eeball::framework::ModuleRegistration<Name> Name##Registration_;
