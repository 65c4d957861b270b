// The one translation unit that compiles toml++ (TOML_HEADER_ONLY=0 elsewhere).
#define TOML_IMPLEMENTATION
#include "eeball/framework/Config.h"

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "eeball/framework/DataPaths.h"

namespace eeball::framework
{
std::string where(const std::string& file, const toml::source_region& region)
{
  // a value from a layer names the layer's file (parseConfigFile keeps every node's source)
  const std::string& f = region.path && !region.path->empty() ? *region.path : file;
  if(!region.begin)
    return f;
  return f + ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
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

namespace
{
namespace fs = std::filesystem;

toml::table parseOneFile(const std::string& path)
{
  std::ifstream in(path);
  if(!in)
    throw ConfigError(path + ": cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  return parseConfigText(text.str(), path);
}

/// Overlay's keys over base's: tables merged key by key, anything else replaced. The overlay's nodes
/// are moved, not copied: a copied toml++ node loses its source (file, line), a moved one keeps it.
void mergeInto(toml::table& base, toml::table& overlay)
{
  for(auto&& [key, node] : overlay)
  {
    toml::node* below = base.get(key);
    if(below && below->is_table() && node.is_table())
      mergeInto(*below->as_table(), *node.as_table());
    else
      base.insert_or_assign(key, std::move(node));
  }
}

/// The base file a layer extends ("" for none), resolved against the layer's folder.
std::string extendsOf(const std::string& path, const toml::table& t)
{
  const toml::node* e = t.get("extends");
  if(!e)
    return "";
  const auto v = e->value_exact<std::string>();
  if(!v || v->empty())
    throw ConfigError(where(path, *e) + ": extends must name a file (relative to this file's folder)");
  const fs::path base(*v);
  return base.is_absolute() ? base.string() : (fs::path(path).parent_path() / base).lexically_normal().string();
}

/// path relative to <data root>/config, or "" when it lies elsewhere (or no data root exists).
std::string relativeToConfigRoot(const std::string& path)
{
  std::error_code ec;
  fs::path root;
  try
  {
    root = fs::weakly_canonical(dataRoot() / "config", ec);
  }
  catch(const std::exception&)
  {
    return "";
  }
  const fs::path file = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if(ec)
    return "";
  const fs::path rel = file.lexically_relative(root);
  if(rel.empty() || *rel.begin() == ".." || *rel.begin() == "robots" || *rel.begin() == "locations")
    return "";
  return rel.string();
}

bool plainName(const std::string& n)
{
  if(n.empty() || n == "." || n == "..")
    return false;
  for(char c : n)
    if(!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.')
      return false;
  return true;
}

ConfigOverlays& overlays()
{
  static ConfigOverlays o = [] {
    ConfigOverlays d;
    if(const char* r = std::getenv("EEBALL_ROBOT"))
      d.robot = r;
    if(const char* l = std::getenv("EEBALL_LOCATION"))
      d.location = l;
    return d;
  }();
  return o;
}

/// path and the files it extends, lowest first (files, and their tables when asked for); stack: the
/// files extending it (a file met again is a cycle).
void chain(const std::string& path, std::vector<std::string>& stack, std::vector<std::string>& files,
           std::vector<toml::table>* tables)
{
  for(const std::string& seen : stack)
    if(fs::path(seen).lexically_normal() == fs::path(path).lexically_normal())
      throw ConfigError(stack.front() + ": extends cycle through " + path);
  toml::table t = parseOneFile(path);
  const std::string base = extendsOf(path, t);
  if(!base.empty())
  {
    stack.push_back(path);
    chain(base, stack, files, tables);
    stack.pop_back();
  }
  files.push_back(path);
  if(tables)
  {
    t.erase("extends");
    tables->push_back(std::move(t));
  }
}

std::vector<std::string> layers(const std::string& path, std::vector<toml::table>* tables)
{
  std::vector<std::string> files, stack;
  chain(path, stack, files, tables);
  const std::string rel = relativeToConfigRoot(path);
  const ConfigOverlays& o = overlays();
  if(!rel.empty())
    for(const auto& [kind, name] : {std::pair<const char*, std::string>{"locations", o.location}, {"robots", o.robot}})
    {
      if(name.empty())
        continue;
      const fs::path overlay = dataRoot() / "config" / kind / name / rel;
      if(!fs::is_regular_file(overlay))
        continue;
      chain(overlay.string(), stack, files, tables);
    }
  return files;
}
} // namespace

toml::table parseConfigFile(const std::string& path)
{
  std::vector<toml::table> tables;
  layers(path, &tables);
  toml::table merged = std::move(tables.front());
  for(std::size_t i = 1; i < tables.size(); ++i)
    mergeInto(merged, tables[i]);
  return merged;
}

std::vector<std::string> configLayers(const std::string& path) { return layers(path, nullptr); }

void setConfigOverlays(const ConfigOverlays& o)
{
  for(const auto& [kind, name] : {std::pair<const char*, std::string>{"robots", o.robot}, {"locations", o.location}})
  {
    if(name.empty())
      continue;
    const std::string what = std::string(kind) == "robots" ? "robot" : "location";
    if(!plainName(name))
      throw ConfigError(what + " '" + name + "' must be a plain name (letters, digits, '-', '_', '.')");
    const fs::path dir = dataRoot() / "config" / kind / name;
    if(!fs::is_directory(dir))
    {
      std::string known;
      std::error_code ec;
      std::set<std::string> names;
      for(const auto& e : fs::directory_iterator(dataRoot() / "config" / kind, ec))
        if(e.is_directory())
          names.insert(e.path().filename().string());
      for(const std::string& n : names)
        known += (known.empty() ? "" : ", ") + n;
      throw ConfigError("unknown " + what + " '" + name + "': no folder " + dir.string() +
                        (known.empty() ? "" : " (known: " + known + ")"));
    }
  }
  overlays() = o;
}

const ConfigOverlays& configOverlays() { return overlays(); }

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
