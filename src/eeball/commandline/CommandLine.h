#pragma once
// One command-line style for every program, on CLI11: `PROGRAM --help` prints "usage: PROGRAM ..."
// and the options on stdout (exit 0); a usage error prints "PROGRAM: what is wrong" and
// "(PROGRAM --help lists the options)" on stderr (exit 2): an unknown option, a missing value,
// a value outside its range, options that exclude each other. An option given twice keeps the last
// value, as the hand-written loops before did.
//
//   eeball::commandline::CommandLine cl("cnn_infer", "Runs the CNN on patches.", "--stage1 FILE ... [options]");
//   cl.app().add_option("--batch", batch, "patches per call")->check(integerIn(1, 4096));
//   if(const auto exit = cl.parse(argc, argv)) return *exit;
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace eeball::commandline
{
/// Exit code of a usage error (every program).
constexpr int usageExit = 2;

class CommandLine
{
public:
  /// usage: what follows the program's name on the "usage:" line; description: a paragraph after it.
  CommandLine(std::string program, std::string description, std::string usage = "[options]");

  CLI::App& app() { return app_; }
  const std::string& program() const { return program_; }

  /// Parses argv. std::nullopt: go on; else the exit code for main to return (0 after --help,
  /// usageExit after a usage error, both already printed).
  std::optional<int> parse(int argc, const char* const* argv);
  /// The same for a list of arguments (without the program name; tests).
  std::optional<int> parse(std::vector<std::string> args);

  /// A usage error found after parsing (options that go together or exclude each other): printed in
  /// the same style; returns usageExit.
  int usageError(const std::string& message) const;

  /// The --help text.
  std::string help() const { return app_.help(); }

private:
  std::optional<int> handle(const CLI::ParseError& e);

  std::string program_;
  CLI::App app_;
};

/// The message of a parse error in the project's style ("--fps needs an integer in [1, 240], got '0'").
std::string describe(const CLI::ParseError& e, const CLI::App& app);

/// A whole integer in [lo, hi] ("--count needs an integer in [1, 100], got 'x'").
CLI::Validator integerIn(long long lo, long long hi);
/// A finite number in [lo, hi], or (lo, hi] with loOpen.
CLI::Validator numberIn(double lo, double hi, bool loOpen = false);
/// One of the given words ("--camera must be top or bottom, got 'left'").
CLI::Validator oneOf(std::vector<std::string> words);
/// A value ok(v) accepts ("--level must be a CNN level (scalar, sse42, avx2), got 'x'").
CLI::Validator satisfies(std::function<bool(const std::string&)> ok, std::string what);
} // namespace eeball::commandline
