#include "eeball/commandline/CommandLine.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace eeball::commandline
{
namespace
{
/// "usage: PROGRAM USAGE" and the description first (CLI11 puts the description above its "Usage:"),
/// option texts wrapped to the width of a terminal.
class Formatter : public CLI::Formatter
{
public:
  explicit Formatter(std::string usage) : usage_(std::move(usage)) {}
  std::string make_usage(const CLI::App* app, std::string) const override
  {
    const std::string d = app->get_description();
    return "usage: " + app->get_name() + " " + usage_ + "\n" + (d.empty() ? "" : d + "\n");
  }
  std::string make_description(const CLI::App*) const override { return ""; }
  std::string make_option_desc(const CLI::Option* opt) const override
  {
    return wrap(CLI::Formatter::make_option_desc(opt), 100 - get_column_width());
  }

private:
  /// words of text on lines of at most width characters (CLI11 indents each line after a '\n')
  static std::string wrap(const std::string& text, std::size_t width)
  {
    std::string out, line;
    std::size_t start = 0;
    while(start < text.size())
    {
      std::size_t end = text.find(' ', start);
      if(end == std::string::npos)
        end = text.size();
      const std::string word = text.substr(start, end - start);
      if(!line.empty() && line.size() + 1 + word.size() > width)
      {
        out += line + "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
      start = end + 1;
    }
    return out + line;
  }
  std::string usage_;
};

std::string joinWords(const std::vector<std::string>& words)
{
  std::string s;
  for(std::size_t i = 0; i < words.size(); ++i)
    s += (i == 0 ? "" : i + 1 == words.size() ? (words.size() == 2 ? " or " : ", or ") : ", ") + words[i];
  return s;
}
} // namespace

CommandLine::CommandLine(std::string program, std::string description, std::string usage)
  : program_(std::move(program)), app_(std::move(description), program_)
{
  app_.formatter(std::make_shared<Formatter>(std::move(usage)));
  app_.get_formatter()->column_width(30);
  app_.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app_.set_help_flag("-h,--help", "print this help and exit");
}

std::optional<int> CommandLine::parse(int argc, const char* const* argv)
{
  try
  {
    app_.parse(argc, argv);
  }
  catch(const CLI::ParseError& e)
  {
    return handle(e);
  }
  return std::nullopt;
}

std::optional<int> CommandLine::parse(std::vector<std::string> args)
{
  std::vector<const char*> argv{program_.c_str()};
  for(const std::string& a : args)
    argv.push_back(a.c_str());
  return parse(int(argv.size()), argv.data());
}

std::optional<int> CommandLine::handle(const CLI::ParseError& e)
{
  if(dynamic_cast<const CLI::CallForHelp*>(&e) || dynamic_cast<const CLI::CallForAllHelp*>(&e))
  {
    std::printf("%s", app_.help().c_str());
    return 0;
  }
  return usageError(describe(e, app_));
}

int CommandLine::usageError(const std::string& message) const
{
  std::fprintf(stderr, "%s: %s\n(%s --help lists the options)\n", program_.c_str(), message.c_str(), program_.c_str());
  return usageExit;
}

std::string describe(const CLI::ParseError& e, const CLI::App& app)
{
  std::string msg = e.what();
  if(dynamic_cast<const CLI::ExtrasError*>(&e))
  {
    const std::vector<std::string> extra = app.remaining();
    std::string quoted;
    for(const std::string& a : extra)
      quoted += (quoted.empty() ? "'" : " '") + a + "'";
    return (extra.size() == 1 ? "unknown argument " : "unknown arguments ") + quoted;
  }
  if(dynamic_cast<const CLI::ArgumentMismatch*>(&e))
  {
    // "--count: 1 required INT missing": no value after the option
    const auto colon = msg.find(':');
    if(colon != std::string::npos && msg.find("missing") != std::string::npos)
      return msg.substr(0, colon) + " needs a value";
  }
  if(dynamic_cast<const CLI::ValidationError*>(&e) || dynamic_cast<const CLI::ConversionError*>(&e))
  {
    // CLI11 writes "--fps: needs an integer ..."; the project's style has no colon after the option
    const auto colon = msg.find(": ");
    if(colon != std::string::npos && msg.rfind("-", 0) == 0)
      return msg.substr(0, colon) + " " + msg.substr(colon + 2);
  }
  if(dynamic_cast<const CLI::RequiredError*>(&e))
  {
    // "--stage1 is required"
    const std::string prefix = "RequiredError: ";
    if(msg.rfind(prefix, 0) == 0)
      msg = msg.substr(prefix.size());
  }
  return msg;
}

CLI::Validator integerIn(long long lo, long long hi)
{
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& v) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long r = std::strtoll(v.c_str(), &end, 10);
        if(v.empty() || *end || errno || r < lo || r > hi)
          return "needs an integer in " + range + ", got '" + v + "'";
        return "";
      },
      "INT in " + range);
}

CLI::Validator numberIn(double lo, double hi, bool loOpen)
{
  char b[96];
  std::snprintf(b, sizeof b, "%s%g, %g]", loOpen ? "(" : "[", lo, hi);
  const std::string range = b;
  return CLI::Validator(
      [lo, hi, loOpen, range](std::string& v) -> std::string {
        char* end = nullptr;
        const double r = std::strtod(v.c_str(), &end);
        if(v.empty() || *end || !std::isfinite(r) || r < lo || (loOpen && r <= lo) || r > hi)
          return "needs a number in " + range + ", got '" + v + "'";
        return "";
      },
      "NUMBER in " + range);
}

CLI::Validator oneOf(std::vector<std::string> words)
{
  const std::string list = joinWords(words);
  std::string alternatives;
  for(const std::string& w : words)
    alternatives += (alternatives.empty() ? "" : "|") + w;
  return CLI::Validator(
      [words, list](std::string& v) -> std::string {
        for(const std::string& w : words)
          if(v == w)
            return "";
        return "must be " + list + ", got '" + v + "'";
      },
      alternatives);
}
CLI::Validator satisfies(std::function<bool(const std::string&)> ok, std::string what)
{
  return CLI::Validator(
      [ok, what](std::string& v) -> std::string { return ok(v) ? "" : "must be " + what + ", got '" + v + "'"; }, "");
}
} // namespace eeball::commandline
