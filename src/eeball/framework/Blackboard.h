#pragma once
// The blackboard: one instance of every representation a process uses, keyed
// by type. Modules hold references into it, so entries never move once made.
#include <memory>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <unordered_map>

namespace eeball::framework
{
class Blackboard
{
public:
  Blackboard() = default;
  Blackboard(const Blackboard&) = delete;
  Blackboard& operator=(const Blackboard&) = delete;

  /// The entry for T, default-constructed on first access.
  template<typename T> T& get(const char* name)
  {
    auto it = entries_.find(typeid(T));
    if(it == entries_.end())
    {
      Entry e{name, std::shared_ptr<void>(new T(), [](void* p) { delete static_cast<T*>(p); })};
      it = entries_.emplace(std::type_index(typeid(T)), std::move(e)).first;
    }
    return *static_cast<T*>(it->second.object.get());
  }

  template<typename T> bool has() const { return entries_.count(typeid(T)) != 0; }
  std::size_t size() const { return entries_.size(); }

  /// The blackboard that modules under construction bind their references to.
  /// Set by ModuleManager around each module's constructor (one thread only).
  static Blackboard& current()
  {
    if(!current_)
      throw std::logic_error("a module was constructed outside ModuleManager (no current blackboard)");
    return *current_;
  }

  class Scope  ///< makes a blackboard current for the lifetime of the scope
  {
  public:
    explicit Scope(Blackboard& bb) : previous_(current_) { current_ = &bb; }
    ~Scope() { current_ = previous_; }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
  private:
    Blackboard* previous_;
  };

private:
  struct Entry
  {
    std::string name;
    std::shared_ptr<void> object;
  };
  std::unordered_map<std::type_index, Entry> entries_;
  static inline thread_local Blackboard* current_ = nullptr;
};
} // namespace eeball::framework
