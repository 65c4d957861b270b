#include "eeball/ros2/BridgeConfig.h"

#include <cerrno>
#include <cstdlib>
#include <set>
#include <stdexcept>

#include "eeball/framework/Config.h"

namespace eeball::ros2
{
namespace
{
using framework::ConfigError;
using framework::configValue;
using framework::where;

/// One table of the file: typed reads, and an error for any key nobody read.
class Section
{
public:
  Section(const std::string& file, const toml::table* table, std::string name)
    : file_(file), table_(table), name_(std::move(name)) {}
  bool present() const { return table_ != nullptr; }
  template<typename T> void get(const std::string& key, T& value, bool hasRange = false, double lo = 0, double hi = 0)
  {
    known_.insert(key);
    if(table_)
      if(const toml::node* n = table_->get(key))
        value = configValue<T>(file_, *n, name_ + "." + key, hasRange, lo, hi);
  }
  void qos(const std::string& key, QosSettings& q)
  {
    known_.insert(key);
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    if(!n)
      return;
    const toml::table* t = n->as_table();
    if(!t)
      throw ConfigError(where(file_, *n) + ": " + name_ + "." + key + " must be a table");
    Section s(file_, t, name_ + "." + key);
    std::string reliability = q.reliable ? "reliable" : "best_effort";
    std::string durability = q.transientLocal ? "transient_local" : "volatile";
    s.get("reliability", reliability);
    s.get("durability", durability);
    s.get("depth", q.depth, true, 1, 10000);
    s.rejectUnknownKeys();
    if(reliability != "reliable" && reliability != "best_effort")
      throw ConfigError(where(file_, *n) + ": " + name_ + "." + key + ".reliability must be reliable or best_effort");
    if(durability != "volatile" && durability != "transient_local")
      throw ConfigError(where(file_, *n) + ": " + name_ + "." + key + ".durability must be volatile or transient_local");
    q.reliable = reliability == "reliable";
    q.transientLocal = durability == "transient_local";
  }
  void rejectUnknownKeys() const
  {
    if(!table_)
      return;
    for(const auto& [key, node] : *table_)
      if(!known_.count(std::string(key.str())))
        throw ConfigError(where(file_, node) + ": unknown setting " + name_ + "." + std::string(key.str()));
  }

private:
  const std::string& file_;
  const toml::table* table_;
  std::string name_;
  std::set<std::string> known_;
};

const toml::table* tableOf(const std::string& file, const toml::table& root, const std::string& key)
{
  const toml::node* n = root.get(key);
  if(!n)
    return nullptr;
  if(!n->as_table())
    throw ConfigError(where(file, *n) + ": " + key + " must be a table");
  return n->as_table();
}

BridgeConfig fromTable(const toml::table& root, const std::string& path)
{
  BridgeConfig c;
  c.file = path;
  const std::set<std::string> tables = {"dds", "frames", "tf", "camera", "qos", "out", "lcm", "limits"};
  for(const auto& [key, node] : root)
    if(!tables.count(std::string(key.str())))
      throw ConfigError(where(path, node) + ": unknown table or setting " + std::string(key.str()));

  Section dds(path, tableOf(path, root, "dds"), "dds");
  dds.get("domain", c.domain, true, 0, 232);
  dds.rejectUnknownKeys();

  Section frames(path, tableOf(path, root, "frames"), "frames");
  frames.get("ground", c.groundFrame);
  frames.rejectUnknownKeys();

  Section tf(path, tableOf(path, root, "tf"), "tf");
  tf.get("topic", c.tfTopic);
  tf.get("static_topic", c.tfStaticTopic);
  tf.get("max_age_ms", c.maxTfAgeMs, true, 0.0, 10000.0);
  tf.rejectUnknownKeys();

  Section limits(path, tableOf(path, root, "limits"), "limits");
  limits.get("max_width", c.maxWidth, true, 2, 16384);
  limits.get("max_height", c.maxHeight, true, 2, 16384);
  limits.rejectUnknownKeys();

  Section lcm(path, tableOf(path, root, "lcm"), "lcm");
  lcm.get("url", c.lcmUrl);
  lcm.get("percept_channel", c.perceptChannel);
  lcm.get("model_channel", c.modelChannel);
  lcm.get("timing_channel", c.timingChannel);
  lcm.get("bridge_timing_channel", c.bridgeTimingChannel);
  lcm.rejectUnknownKeys();

  if(const toml::table* cams = tableOf(path, root, "camera"))
  {
    for(const auto& [key, node] : *cams)
    {
      const std::string name(key.str());
      if(name != "top" && name != "bottom")
        throw ConfigError(where(path, node) + ": camera." + name + ": the cameras are camera.top and camera.bottom");
      if(!node.as_table())
        throw ConfigError(where(path, node) + ": camera." + name + " must be a table");
      Section s(path, node.as_table(), "camera." + name);
      CameraTopics t;
      t.name = name;
      t.camera = name == "top" ? 0 : 1;
      t.lcmChannel = name == "top" ? "CAMERA_TOP" : "CAMERA_BOTTOM";
      s.get("image_topic", t.imageTopic);
      s.get("camera_info_topic", t.cameraInfoTopic);
      s.get("lcm_channel", t.lcmChannel);
      s.rejectUnknownKeys();
      if(t.imageTopic.empty() || t.cameraInfoTopic.empty())
        throw ConfigError(where(path, node) + ": camera." + name + " needs image_topic and camera_info_topic");
      c.cameras.push_back(t);
    }
  }
  if(c.cameras.empty())
    throw ConfigError(path + ": no camera: at least [camera.top] with image_topic and camera_info_topic");

  Section qos(path, tableOf(path, root, "qos"), "qos");
  qos.qos("images", c.imageQos);
  qos.qos("camera_info", c.cameraInfoQos);
  qos.qos("tf", c.tfQos);
  qos.qos("tf_static", c.tfStaticQos);
  qos.qos("outputs", c.outputQos);
  qos.rejectUnknownKeys();

  Section out(path, tableOf(path, root, "out"), "out");
  out.get("percept_topic", c.perceptTopic);
  out.get("model_topic", c.modelTopic);
  out.get("diagnostics_topic", c.diagnosticsTopic);
  out.rejectUnknownKeys();
  return c;
}
}  // namespace

BridgeConfig parseBridgeConfig(const std::string& text, const std::string& path)
{
  return fromTable(framework::parseConfigText(text, path), path);
}

BridgeConfig loadBridgeConfig(const std::string& path)
{
  return fromTable(framework::parseConfigFile(path), path);
}

std::string ddsTopicName(const std::string& rosTopic)
{
  return rosTopic.starts_with("/") ? "rt" + rosTopic : "rt/" + rosTopic;
}
std::optional<int> rosDomainFromEnvironment()
{
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if(!env || !*env)
    return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long d = std::strtol(env, &end, 10);
  if(*end != 0 || errno != 0 || d < 0 || d > 232)
    throw std::invalid_argument(std::string("ROS_DOMAIN_ID must be 0..232, not '") + env + "'");
  return static_cast<int>(d);
}
}  // namespace eeball::ros2
