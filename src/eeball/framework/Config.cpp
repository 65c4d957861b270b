// The one translation unit that compiles toml++ (TOML_HEADER_ONLY=0 elsewhere).
#define TOML_IMPLEMENTATION
#include "eeball/framework/Config.h"

#include <fstream>
#include <sstream>

namespace eeball::framework
{
std::string where(const std::string& file, const toml::source_region& region)
{
  if(!region.begin)
    return file;
  return file + ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
}

std::string where(const std::string& file, const toml::node& node)
{
  return where(file, node.source());
}

std::string formatNumber(double value)
{
  std::ostringstream s;
  s.precision(15);
  s << value;
  return s.str();
}

toml::table parseConfigFile(const std::string& path)
{
  std::ifstream in(path);
  if(!in)
    throw ConfigError(path + ": cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  return parseConfigText(text.str(), path);
}

namespace
{
/// Throws for a byte >= 0x80 outside comments and strings (a small TOML lexer: enough to
/// know where comments and basic/literal, single- and multi-line strings are).
void checkAscii(std::string_view text, const std::string& path)
{
  enum class In { code, comment, basic, literal, multiBasic, multiLiteral } in = In::code;
  int line = 1, column = 1;
  for(std::size_t i = 0; i < text.size(); ++i, ++column)
  {
    const char c = text[i];
    const auto startsWith = [&](std::string_view s) { return text.substr(i, s.size()) == s; };
    if(c == '\n')
    {
      ++line;
      column = 0;
      if(in == In::comment || in == In::basic || in == In::literal)
        in = In::code;  // single-line constructs end here (an unterminated string is toml++'s error to report)
      continue;
    }
    switch(in)
    {
      case In::code:
        if(static_cast<unsigned char>(c) >= 0x80)
          throw ConfigError(path + ":" + std::to_string(line) + ":" + std::to_string(column) +
                            ": non-ASCII character outside a comment or string");
        if(c == '#')
          in = In::comment;
        else if(startsWith("\"\"\""))
        {
          in = In::multiBasic;
          i += 2;
        }
        else if(startsWith("'''"))
        {
          in = In::multiLiteral;
          i += 2;
        }
        else if(c == '"')
          in = In::basic;
        else if(c == '\'')
          in = In::literal;
        break;
      case In::basic:
      case In::multiBasic:
        if(c == '\\')
          ++i;  // escaped character
        else if(in == In::basic && c == '"')
          in = In::code;
        else if(in == In::multiBasic && startsWith("\"\"\""))
        {
          in = In::code;
          i += 2;
        }
        break;
      case In::literal:
        if(c == '\'')
          in = In::code;
        break;
      case In::multiLiteral:
        if(startsWith("'''"))
        {
          in = In::code;
          i += 2;
        }
        break;
      case In::comment:
        break;
    }
  }
}
} // namespace

toml::table parseConfigText(std::string_view text, const std::string& path)
{
  checkAscii(text, path);
  try
  {
    return toml::parse(text, std::string_view(path));
  }
  catch(const toml::parse_error& e)
  {
    throw ConfigError(where(path, e.source()) + ": syntax error: " + std::string(e.description()));
  }
}
} // namespace eeball::framework
