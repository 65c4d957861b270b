#pragma once
// Minimal checks for the plain test executables: count failures, print where.
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>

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
} // namespace testing_support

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
