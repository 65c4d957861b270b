#pragma once
// Minimal checks for the plain test executables: count failures, print where; and the one way a
// test program runs its cases (runCases): an unknown case name is a usage error (exit 2), a case
// that ran no check fails, an exception escaping a case fails.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace testing_support
{
inline int& failures()
{
  static int n = 0;
  return n;
}
inline int& checks()
{
  static int n = 0;
  return n;
}
inline void fail(const char* file, int line, const std::string& what)
{
  ++failures();
  std::fprintf(stderr, "%s:%d: FAILED: %s\n", file, line, what.c_str());
}
/// Runs fn and returns the message of the exception it throws ("" if none).
inline std::string thrownMessage(const std::function<void()>& fn)
{
  try
  {
    fn();
  }
  catch(const std::exception& e)
  {
    return e.what();
  }
  return "";
}
inline int finish(const char* name)
{
  std::printf("%s: %d checks, %d failed\n", name, checks(), failures());
  return failures() == 0 ? 0 : 1;
}

using Cases = std::vector<std::pair<std::string, std::function<void()>>>;

/// The cases registered with TEST_CASE (in any file of the program), in registration order.
inline Cases& registeredCases()
{
  static Cases c;
  return c;
}
inline bool registerCase(const char* name, void (*fn)())
{
  registeredCases().emplace_back(name, fn);
  return true;
}

/// Runs the case named argv[1], or every case when there is no argument. Exit code: 0 when every
/// check passed; 1 when a check failed, a case threw or a case ran no check at all (a case that
/// checks nothing tests nothing); 2 for an unknown case name (the known ones are listed).
/// extraArgs: how many arguments after the case name the program's cases read themselves.
inline int runCases(int argc, char** argv, const Cases& cases, int extraArgs = 0)
{
  const char* program = argc > 0 ? argv[0] : "test";
  if(const char* slash = std::strrchr(program, '/'))
    program = slash + 1;
  if(argc > 2 + extraArgs)
  {
    std::fprintf(stderr, "%s: too many arguments\nusage: %s [CASE]\n", program, program);
    return 2;
  }
  std::vector<const std::pair<std::string, std::function<void()>>*> run;
  for(const auto& c : cases)
    if(argc < 2 || c.first == argv[1])
      run.push_back(&c);
  if(run.empty())
  {
    std::fprintf(stderr, "%s: unknown case '%s'; cases:", program, argc > 1 ? argv[1] : "");
    for(const auto& c : cases)
      std::fprintf(stderr, " %s", c.first.c_str());
    std::fprintf(stderr, "\n");
    return 2;
  }
  for(const auto* c : run)
  {
    const int before = checks(), failedBefore = failures();
    bool threw = true;
    try
    {
      c->second();
      threw = false;
    }
    catch(const std::exception& e)
    {
      fail(__FILE__, __LINE__, c->first + ": unexpected exception: " + e.what());
    }
    catch(...)
    {
      fail(__FILE__, __LINE__, c->first + ": unexpected exception");
    }
    if(!threw && checks() == before && failures() == failedBefore)
      fail(__FILE__, __LINE__, c->first + ": ran no check");
  }
  return finish(argc > 1 ? argv[1] : program);
}
/// runCases over the TEST_CASE registrations.
inline int runRegisteredCases(int argc, char** argv, int extraArgs = 0)
{
  return runCases(argc, argv, registeredCases(), extraArgs);
}
} // namespace testing_support

/// A case of the program, run by runRegisteredCases under its name:  TEST_CASE(first_accept_ends_frame) { ... }
#define TEST_CASE(name)                                                                    \
  static void test_case_##name();                                                          \
  [[maybe_unused]] static const bool test_case_registered_##name =                         \
      testing_support::registerCase(#name, test_case_##name);                              \
  static void test_case_##name()

#define CHECK(cond)                                                     \
  do                                                                    \
  {                                                                     \
    ++testing_support::checks();                                        \
    if(!(cond))                                                         \
      testing_support::fail(__FILE__, __LINE__, #cond);                 \
  } while(0)

#define CHECK_NEAR(a, b, tol)                                           \
  do                                                                    \
  {                                                                     \
    ++testing_support::checks();                                        \
    const double va_ = (a), vb_ = (b);                                  \
    if(!(std::fabs(va_ - vb_) <= (tol)))                                \
      testing_support::fail(__FILE__, __LINE__,                         \
                            std::string(#a " ~= " #b ": ") + std::to_string(va_) + " vs " + std::to_string(vb_)); \
  } while(0)

/// Checks that expr throws and that the message contains every given fragment.
#define CHECK_THROWS_WITH(expr, ...)                                                        \
  do                                                                                        \
  {                                                                                         \
    ++testing_support::checks();                                                            \
    const std::string msg_ = testing_support::thrownMessage([&] { expr; });                 \
    if(msg_.empty())                                                                        \
      testing_support::fail(__FILE__, __LINE__, "expected an exception from " #expr);       \
    for(const char* frag_ : {__VA_ARGS__})                                                  \
      if(msg_.find(frag_) == std::string::npos)                                             \
        testing_support::fail(__FILE__, __LINE__, "message '" + msg_ + "' lacks '" + frag_ + "'"); \
  } while(0)
