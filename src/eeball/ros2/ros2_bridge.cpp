// The ROS 2 bridge: a ROS 2 robot's camera images, camera infos and transforms in over DDS
// (Cyclone DDS, ROS 2's topic and type names), image_t with the camera pose at the image's stamp
// out on LCM for perception's pose-in-image graph; BALL_PERCEPT, BALL_MODEL and PERCEPTION_TIMING
// back out as eeball_msgs/msg/BallPercept, BallModel and diagnostic_msgs/msg/DiagnosticArray.
// docs/ros2.md describes the topics, the configuration and what is copied.
//
//   build/bin/ros2_bridge [--config config/ros2/generic.toml] [--url LCM_URL] [--json] [--quiet]
#include <atomic>
#include <chrono>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <lcm/lcm-cpp.hpp>

#include "diagnostic_msgs.h"
#include "eeball/commandline/CommandLine.h"
#include "eeball/framework/Config.h"
#include "eeball/framework/DataPaths.h"
#include "eeball/infrastructure/RawSubscription.h"
#include "eeball/ros2/BridgeConfig.h"
#include "eeball/ros2/BridgeInputs.h"
#include "eeball_msgs.h"
#include "sensor_msgs.h"
#include "spl/ball_model_t.hpp"
#include "spl/ball_percept_t.hpp"
#include "spl/timing_t.hpp"
#include "tf2_msgs.h"

namespace
{
using namespace eeball::ros2;

const char* kDescription =
  "Between a ROS 2 robot's topics (DDS, no ROS installation needed) and eeball's LCM channels:\n"
  "sensor_msgs/Image + CameraInfo and /tf, /tf_static in -> image_t with the camera pose (CAMERA_TOP,\n"
  "CAMERA_BOTTOM); BALL_PERCEPT, BALL_MODEL, PERCEPTION_TIMING -> eeball_msgs/msg/BallPercept,\n"
  "BallModel, diagnostic_msgs/msg/DiagnosticArray (docs/ros2.md).";
const char* kFooter =
  "The DDS domain is ROS_DOMAIN_ID when it is set, else [dds] domain. Cyclone DDS reads its own\n"
  "settings (interfaces, ...) from CYCLONEDDS_URI.\n"
  "Exit codes: 0 stopped by SIGINT/SIGTERM; 1 DDS or LCM cannot be used; 2 usage or config error.";

std::atomic<bool> stopFlag{false};
void onSignal(int) { stopFlag = true; }

int64_t wallMicros()
{
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
    .count();
}

dds_qos_t* makeQos(const QosSettings& s)
{
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, s.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
  dds_qset_durability(q, s.transientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, s.depth);
  return q;
}

enum class InputKind { image, cameraInfo, tf, tfStatic };

struct Input
{
  InputKind kind;
  std::size_t camera = 0;
  dds_entity_t reader = 0;
};

struct OutputCounters
{
  std::atomic<int64_t> percepts{0}, models{0}, diagnostics{0}, lcmUndecodable{0}, ddsWriteErrors{0};
};

/// The strings a DiagnosticStatus points at, kept alive until it is written
struct DiagnosticBuilder
{
  struct Status
  {
    std::string name, message;
    std::vector<std::pair<std::string, std::string>> values;
    uint8_t level = 0;
  };
  std::vector<Status> statuses;

  void write(dds_entity_t writer, const RosTime& stamp, const std::string& frame, OutputCounters& out)
  {
    std::vector<std::vector<diagnostic_msgs_msg_dds__KeyValue_>> kvs(statuses.size());
    std::vector<diagnostic_msgs_msg_dds__DiagnosticStatus_> st(statuses.size());
    static char empty[] = "";
    for(std::size_t i = 0; i < statuses.size(); ++i)
    {
      for(auto& [k, v] : statuses[i].values)
        kvs[i].push_back({k.data(), v.data()});
      st[i].level = statuses[i].level;
      st[i].name = statuses[i].name.data();
      st[i].message = statuses[i].message.data();
      st[i].hardware_id = empty;
      st[i].values._maximum = st[i].values._length = static_cast<uint32_t>(kvs[i].size());
      st[i].values._buffer = kvs[i].data();
      st[i].values._release = false;
    }
    diagnostic_msgs_msg_dds__DiagnosticArray_ a{};
    a.header.stamp.sec = stamp.sec;
    a.header.stamp.nanosec = stamp.nanosec;
    a.header.frame_id = const_cast<char*>(frame.c_str());
    a.status._maximum = a.status._length = static_cast<uint32_t>(st.size());
    a.status._buffer = st.data();
    a.status._release = false;
    if(dds_write(writer, &a) < 0)
      ++out.ddsWriteErrors;
    else
      ++out.diagnostics;
  }
};

std::string jsonCounters(const BridgeInputs::Counters& c, const OutputCounters& o)
{
  std::string s = "{\"images_received\": " + std::to_string(c.imagesReceived) +
                  ", \"images_forwarded\": " + std::to_string(c.imagesForwarded) +
                  ", \"transforms_received\": " + std::to_string(c.transformsReceived) +
                  ", \"camera_infos_received\": " + std::to_string(c.cameraInfosReceived) + ", \"rejected\": {";
  bool first = true;
  for(auto& [k, v] : c.rejected)
  {
    s += (first ? "\"" : ", \"") + k + "\": " + std::to_string(v);
    first = false;
  }
  s += "}, \"inputs_rejected\": {";
  first = true;
  for(auto& [k, v] : c.inputsRejected)
  {
    s += (first ? "\"" : ", \"") + k + "\": " + std::to_string(v);
    first = false;
  }
  s += "}, \"unknown_encodings\": {";
  first = true;
  for(auto& [k, v] : c.unknownEncodings)
  {
    std::string name;
    for(char ch : k)  // the encoding came from the wire: only printable ASCII, quoted
      name += (ch >= 0x20 && ch < 0x7f && ch != '"' && ch != '\\') ? ch : '?';
    s += (first ? "\"" : ", \"") + name + "\": " + std::to_string(v);
    first = false;
  }
  s += "}, \"percepts_published\": " + std::to_string(o.percepts.load()) +
       ", \"models_published\": " + std::to_string(o.models.load()) +
       ", \"diagnostics_published\": " + std::to_string(o.diagnostics.load()) +
       ", \"lcm_undecodable\": " + std::to_string(o.lcmUndecodable.load()) +
       ", \"dds_write_errors\": " + std::to_string(o.ddsWriteErrors.load()) + "}";
  return s;
}

class Bridge
{
public:
  Bridge(BridgeConfig config, int domain, bool quiet)
    : config_(std::move(config)), domain_(domain), quiet_(quiet), lcm_(config_.lcmUrl),
      inputs_(config_, wallMicros() / 33333)  // 30 Hz periods since the epoch, as the camera process
  {
    inputs_.onFirstProblem = [](const std::string& reason, const std::string& detail) {
      std::fprintf(stderr, "ros2_bridge: %s: %s (counted; reported once)\n", reason.c_str(), detail.c_str());
    };
  }
  ~Bridge()
  {
    if(participant_ > 0)
      dds_delete(participant_);
  }

  int run()
  {
    if(!lcm_.good())
    {
      std::fprintf(stderr, "ros2_bridge: cannot use LCM at %s\n", config_.lcmUrl.c_str());
      return 1;
    }
    if(!openDds())
      return 1;
    eeball::infrastructure::RawSubscriptions subs(lcm_);
    subs.subscribe(config_.perceptChannel, [this](const uint8_t* d, std::size_t n, const char*) { onPercept(d, n); });
    subs.subscribe(config_.modelChannel, [this](const uint8_t* d, std::size_t n, const char*) { onModel(d, n); });
    subs.subscribe(config_.timingChannel, [this](const uint8_t* d, std::size_t n, const char*) { onTiming(d, n); });
    std::thread lcmThread([this] {
      while(!stopFlag)
        lcm_.handleTimeout(100);
    });
    std::fprintf(stderr, "ros2_bridge: domain %d, ground frame %s, %zu camera(s) (%s)\n", domain_,
                 config_.groundFrame.c_str(), config_.cameras.size(), config_.file.c_str());
    ddsLoop();
    lcmThread.join();
    publishBridgeStatus();
    return 0;
  }

  std::string summary() const { return jsonCounters(inputs_.counters(), outputs_); }

private:
  dds_entity_t topic(const dds_topic_descriptor_t* desc, const std::string& rosName)
  {
    const dds_entity_t t = dds_create_topic(participant_, desc, ddsTopicName(rosName).c_str(), nullptr, nullptr);
    if(t < 0)
      std::fprintf(stderr, "ros2_bridge: cannot create topic %s: %s\n", ddsTopicName(rosName).c_str(),
                   dds_strretcode(t));
    return t;
  }
  bool addReader(const dds_topic_descriptor_t* desc, const std::string& rosName, const QosSettings& q, Input in)
  {
    const dds_entity_t t = topic(desc, rosName);
    if(t < 0)
      return false;
    dds_qos_t* qos = makeQos(q);
    in.reader = dds_create_reader(participant_, t, qos, nullptr);
    dds_delete_qos(qos);
    if(in.reader < 0)
      return false;
    const dds_entity_t cond = dds_create_readcondition(in.reader, DDS_ANY_STATE);
    if(cond < 0 || dds_waitset_attach(waitset_, cond, static_cast<dds_attach_t>(inputs_list_.size())) < 0)
      return false;
    inputs_list_.push_back(in);
    return true;
  }
  dds_entity_t addWriter(const dds_topic_descriptor_t* desc, const std::string& rosName)
  {
    const dds_entity_t t = topic(desc, rosName);
    if(t < 0)
      return t;
    dds_qos_t* qos = makeQos(config_.outputQos);
    const dds_entity_t w = dds_create_writer(participant_, t, qos, nullptr);
    dds_delete_qos(qos);
    return w;
  }

  bool openDds()
  {
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_), nullptr, nullptr);
    if(participant_ < 0)
    {
      std::fprintf(stderr, "ros2_bridge: cannot create a DDS participant on domain %d: %s\n", domain_,
                   dds_strretcode(participant_));
      return false;
    }
    waitset_ = dds_create_waitset(participant_);
    bool ok = waitset_ > 0;
    for(std::size_t i = 0; ok && i < config_.cameras.size(); ++i)
    {
      const CameraTopics& c = config_.cameras[i];
      ok = addReader(&sensor_msgs_msg_dds__Image__desc, c.imageTopic, config_.imageQos, {InputKind::image, i}) &&
           addReader(&sensor_msgs_msg_dds__CameraInfo__desc, c.cameraInfoTopic, config_.cameraInfoQos,
                     {InputKind::cameraInfo, i});
    }
    ok = ok && addReader(&tf2_msgs_msg_dds__TFMessage__desc, config_.tfTopic, config_.tfQos, {InputKind::tf}) &&
         addReader(&tf2_msgs_msg_dds__TFMessage__desc, config_.tfStaticTopic, config_.tfStaticQos,
                   {InputKind::tfStatic});
    if(ok)
    {
      perceptWriter_ = addWriter(&eeball_msgs_msg_dds__BallPercept__desc, config_.perceptTopic);
      modelWriter_ = addWriter(&eeball_msgs_msg_dds__BallModel__desc, config_.modelTopic);
      diagnosticsWriter_ = addWriter(&diagnostic_msgs_msg_dds__DiagnosticArray__desc, config_.diagnosticsTopic);
      ok = perceptWriter_ > 0 && modelWriter_ > 0 && diagnosticsWriter_ > 0;
    }
    if(!ok)
      std::fprintf(stderr, "ros2_bridge: cannot create the DDS readers and writers\n");
    return ok;
  }

  void ddsLoop()
  {
    std::vector<dds_attach_t> triggered(inputs_list_.size());
    std::vector<uint8_t> encoded;
    int64_t lastStatus = wallMicros();
    while(!stopFlag)
    {
      const dds_return_t n = dds_waitset_wait(waitset_, triggered.data(), triggered.size(), DDS_MSECS(100));
      for(dds_return_t i = 0; i < n; ++i)
        drain(inputs_list_[static_cast<std::size_t>(triggered[static_cast<std::size_t>(i)])], encoded);
      if(wallMicros() - lastStatus >= 1000000)
      {
        lastStatus = wallMicros();
        publishBridgeStatus();
      }
    }
  }

  void drain(const Input& in, std::vector<uint8_t>& encoded)
  {
    struct ddsi_serdata* sample = nullptr;
    dds_sample_info_t info;
    while(dds_takecdr(in.reader, &sample, 1, &info, DDS_ANY_STATE) > 0)
    {
      if(info.valid_data)
      {
        // the serialized sample as it arrived, encapsulation header first: a view, no copy
        ddsrt_iovec_t ref;
        const uint32_t size = ddsi_serdata_size(sample);
        struct ddsi_serdata* held = ddsi_serdata_to_ser_ref(sample, 0, size, &ref);
        const auto* bytes = static_cast<const uint8_t*>(ref.iov_base);
        const std::size_t n = ref.iov_len;
        switch(in.kind)
        {
          case InputKind::image:
            if(inputs_.onImage(in.camera, bytes, n, encoded))
              lcm_.publish(config_.cameras[in.camera].lcmChannel, encoded.data(), static_cast<unsigned>(encoded.size()));
            break;
          case InputKind::cameraInfo: inputs_.onCameraInfo(in.camera, bytes, n); break;
          case InputKind::tf: inputs_.onTf(bytes, n, false); break;
          case InputKind::tfStatic: inputs_.onTf(bytes, n, true); break;
        }
        ddsi_serdata_to_ser_unref(held, &ref);
      }
      ddsi_serdata_unref(sample);
    }
  }

  void onPercept(const uint8_t* data, std::size_t size)
  {
    spl::ball_percept_t p{};
    if(p.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size))
    {
      ++outputs_.lcmUndecodable;
      return;
    }
    eeball_msgs_msg_dds__BallPercept_ m{};
    const RosTime stamp = inputs_.stampOf(p.camera, p.utime);
    m.header.stamp.sec = stamp.sec;
    m.header.stamp.nanosec = stamp.nanosec;
    m.header.frame_id = const_cast<char*>(config_.groundFrame.c_str());
    m.camera = static_cast<uint8_t>(p.camera);
    m.seen = p.seen;
    m.status = static_cast<uint8_t>(p.status);
    m.position.x = p.position_x;
    m.position.y = p.position_y;
    m.image_x = p.center_x;
    m.image_y = p.center_y;
    m.image_radius = p.radius_px;
    m.confidence = p.confidence;
    m.candidates = p.candidates;
    m.candidates_tried = p.candidates_tried;
    if(dds_write(perceptWriter_, &m) < 0)
      ++outputs_.ddsWriteErrors;
    else
      ++outputs_.percepts;
  }

  void onModel(const uint8_t* data, std::size_t size)
  {
    spl::ball_model_t b{};
    if(b.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size))
    {
      ++outputs_.lcmUndecodable;
      return;
    }
    eeball_msgs_msg_dds__BallModel_ m{};
    const RosTime stamp = RosTime::fromNanos(b.utime * 1000), seen = RosTime::fromNanos(b.last_seen_utime * 1000);
    m.header.stamp.sec = stamp.sec;
    m.header.stamp.nanosec = stamp.nanosec;
    m.header.frame_id = const_cast<char*>(config_.groundFrame.c_str());
    m.valid = b.valid;
    m.lost = b.lost;
    m.position.x = b.position[0];
    m.position.y = b.position[1];
    m.velocity.x = b.velocity[0];
    m.velocity.y = b.velocity[1];
    std::memcpy(m.covariance, b.covariance, sizeof(m.covariance));
    m.last_seen.sec = seen.sec;
    m.last_seen.nanosec = seen.nanosec;
    m.camera = static_cast<uint8_t>(b.camera);
    m.percepts_accepted = b.percepts_accepted;
    m.percepts_rejected = b.percepts_rejected;
    if(dds_write(modelWriter_, &m) < 0)
      ++outputs_.ddsWriteErrors;
    else
      ++outputs_.models;
  }

  void onTiming(const uint8_t* data, std::size_t size)
  {
    spl::timing_t t{};
    if(t.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size))
    {
      ++outputs_.lcmUndecodable;
      return;
    }
    DiagnosticBuilder d;
    DiagnosticBuilder::Status s;
    s.name = "eeball/" + t.process + "/" + (t.camera == 0 ? "top" : "bottom");
    s.message = "frame " + std::to_string(t.frame_id) + ": " + std::to_string(t.total_us) + " us";
    s.level = 0;
    auto add = [&](const std::string& k, int64_t v) { s.values.emplace_back(k, std::to_string(v)); };
    add("total_us", t.total_us);
    add("receive_to_publish_us", t.receive_to_publish_us);
    add("frames_received", t.frames_received);
    add("frames_processed", t.frames_processed);
    add("frames_dropped", t.frames_dropped);
    add("messages_rejected", t.messages_rejected);
    add("candidates", t.candidates);
    add("early_exits", t.early_exits);
    for(std::size_t i = 0; i < t.module_names.size() && i < t.module_us.size(); ++i)
      add("module_us/" + t.module_names[i], t.module_us[i]);
    for(std::size_t i = 0; i < t.reject_reasons.size() && i < t.reject_counts.size(); ++i)
      add("rejected/" + t.reject_reasons[i], t.reject_counts[i]);
    d.statuses.push_back(std::move(s));
    d.write(diagnosticsWriter_, inputs_.stampOf(t.camera, t.utime), config_.groundFrame, outputs_);
  }

  /// the bridge's own counters: timing_t on LCM (bridge_timing_channel) and a DiagnosticStatus
  void publishBridgeStatus()
  {
    const BridgeInputs::Counters c = inputs_.counters();
    spl::timing_t t{};
    t.utime = wallMicros();
    t.process = "ros2_bridge";
    t.frames_received = c.imagesReceived;
    t.frames_processed = c.imagesForwarded;
    for(auto& [k, v] : c.rejected)  // images only: messages_rejected + frames_processed = frames_received
    {
      t.reject_reasons.push_back(k);
      t.reject_counts.push_back(v);
      t.messages_rejected += v;
    }
    t.num_reject_reasons = static_cast<int16_t>(t.reject_reasons.size());
    t.receive_to_publish_us = -1;
    lcm_.publish(config_.bridgeTimingChannel, &t);

    DiagnosticBuilder d;
    DiagnosticBuilder::Status s;
    s.name = "eeball/ros2_bridge";
    s.message = std::to_string(c.imagesForwarded) + " of " + std::to_string(c.imagesReceived) + " images forwarded";
    s.level = c.imagesForwarded == c.imagesReceived ? 0 : 1;
    s.values.emplace_back("images_received", std::to_string(c.imagesReceived));
    s.values.emplace_back("images_forwarded", std::to_string(c.imagesForwarded));
    for(auto& [k, v] : c.rejected)
      s.values.emplace_back("rejected/" + k, std::to_string(v));
    for(auto& [k, v] : c.inputsRejected)
      s.values.emplace_back("inputs_rejected/" + k, std::to_string(v));
    d.statuses.push_back(std::move(s));
    d.write(diagnosticsWriter_, RosTime::fromNanos(t.utime * 1000), config_.groundFrame, outputs_);
    if(!quiet_)
      std::fprintf(stderr, "ros2_bridge: %s\n", summary().c_str());
  }

  BridgeConfig config_;
  int domain_;
  bool quiet_;
  lcm::LCM lcm_;
  BridgeInputs inputs_;
  OutputCounters outputs_;
  dds_entity_t participant_ = 0, waitset_ = 0;
  dds_entity_t perceptWriter_ = 0, modelWriter_ = 0, diagnosticsWriter_ = 0;
  std::vector<Input> inputs_list_;
};

}  // namespace

int main(int argc, char** argv)
{
  std::string configPath, url;
  bool json = false, quiet = false;
  eeball::commandline::CommandLine cl("ros2_bridge", kDescription, "[--config FILE] [--url LCM_URL] [--json] [--quiet]");
  CLI::App& app = cl.app();
  app.footer(kFooter);
  app.add_option("--config", configPath, "the bridge's config (default <data root>/config/ros2/generic.toml)")
      ->type_name("FILE");
  app.add_option("--url", url, "the LCM URL (overrides [lcm] url)")->type_name("LCM_URL");
  app.add_flag("--json", json, "print a JSON line of the counters on stdout at the end");
  app.add_flag("--quiet", quiet, "no counter lines on stderr (problems are still reported, once each)");
  if(const auto exit = cl.parse(argc, argv))
    return *exit;
  BridgeConfig config;
  try
  {
    config = loadBridgeConfig(configPath.empty() ? eeball::framework::dataPath("config/ros2/generic.toml") : configPath);
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "ros2_bridge: %s\n", e.what());
    return 2;
  }
  if(!url.empty())
    config.lcmUrl = url;
  int domain = config.domain;
  try
  {
    domain = rosDomainFromEnvironment().value_or(domain);
  }
  catch(const std::invalid_argument& e)
  {
    return cl.usageError(e.what());
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  Bridge bridge(config, domain, quiet);
  const int rc = bridge.run();
  if(json)
    std::printf("%s\n", bridge.summary().c_str());
  return rc;
}
