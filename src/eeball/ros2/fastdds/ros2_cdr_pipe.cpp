// A ROS 2 peer on Fast DDS (ROS 2 Humble's default DDS) that moves serialized messages between
// DDS topics and a pipe: records from stdin are published on the declared topics as they are
// (CDR bytes made elsewhere: a ROS 2 bag, eeball.ros2.cdr), samples of the subscribed topics are
// written to stdout. It knows no message type: the type name travels as ROS 2 names it
// (sensor_msgs::msg::dds_::Image_), the bytes are the CDR a ROS 2 node sends.
//
//   ros2_cdr_pipe [--publish TOPIC=TYPE[@QOS]]... [--subscribe TOPIC=TYPE[@QOS]]...
//                 [--domain N] [--interface 127.0.0.1] [--wait-match-ms MS]
//
// A record on either pipe: uint8 index (of the --publish / --subscribe option, from 0),
// uint32 little-endian length, the serialized sample (encapsulation header first). Once the
// publishers matched (--wait-match-ms) and settled (--settle-ms), stdout gets the record
// 255 with no bytes: write to stdin after it.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "eeball/commandline/CommandLine.h"
#include "eeball/ros2/BridgeConfig.h"

namespace
{
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

const char* kDescription =
  "Publishes serialized ROS 2 messages read from stdin on DDS topics and writes the samples of the\n"
  "subscribed topics to stdout, over Fast DDS (docs/ros2.md). TOPIC is the ROS name (/tf: DDS topic\n"
  "rt/tf), TYPE the ROS 2 DDS type name (tf2_msgs::msg::dds_::TFMessage_), QOS one of sensor (best\n"
  "effort, keep last 5; the default), reliable (keep last 100), latched (reliable, transient local).\n"
  "A record, both ways: uint8 index of the topic's option, uint32 little-endian length, the bytes;\n"
  "stdout starts with the record 255 of no bytes once the publishers are ready.";

std::atomic<bool> stopFlag{false};
void onSignal(int) { stopFlag = true; }

/// A sample of any type: its serialized bytes, encapsulation header included
struct RawSample
{
  std::vector<uint8_t> bytes;
};

class RawType : public fdds::TopicDataType
{
public:
  explicit RawType(const std::string& name)
  {
    setName(name.c_str());
    m_typeSize = 64 * 1024;  // a hint for payload pools; larger samples are sized by the provider
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override
  {
    const auto* s = static_cast<RawSample*>(data);
    if(s->bytes.size() < 4 || s->bytes.size() > payload->max_size)
      return false;
    std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
    payload->length = static_cast<uint32_t>(s->bytes.size());
    payload->encapsulation = (s->bytes[1] & 1) ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override
  {
    static_cast<RawSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override
  {
    const auto n = static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size());
    return [n] { return n; };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

struct TopicSpec
{
  std::string rosName, type, qos = "sensor";
};

TopicSpec parseSpec(const std::string& text)
{
  TopicSpec s;
  const auto eq = text.find('=');
  if(eq == std::string::npos || eq == 0)
    throw std::runtime_error("'" + text + "' is not TOPIC=TYPE[@QOS]");
  s.rosName = text.substr(0, eq);
  std::string rest = text.substr(eq + 1);
  if(const auto at = rest.find('@'); at != std::string::npos)
  {
    s.qos = rest.substr(at + 1);
    rest = rest.substr(0, at);
  }
  s.type = rest;
  if(s.type.empty() || (s.qos != "sensor" && s.qos != "reliable" && s.qos != "latched"))
    throw std::runtime_error("'" + text + "': QOS must be sensor, reliable or latched");
  return s;
}

std::string ddsName(const std::string& ros) { return ros.rfind('/', 0) == 0 ? "rt" + ros : "rt/" + ros; }

template<class Qos> void applyQos(Qos& q, const std::string& name)
{
  const bool reliable = name != "sensor";
  q.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = name == "latched" ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = name == "sensor" ? 5 : 100;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
}

std::mutex outMutex;
bool writeAll(int fd, const void* data, std::size_t n)
{
  const auto* p = static_cast<const uint8_t*>(data);
  while(n > 0)
  {
    const ssize_t w = ::write(fd, p, n);
    if(w <= 0)
      return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}
bool readAll(int fd, void* data, std::size_t n)
{
  auto* p = static_cast<uint8_t*>(data);
  while(n > 0)
  {
    const ssize_t r = ::read(fd, p, n);
    if(r <= 0)
      return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

class ReaderListener : public fdds::DataReaderListener
{
public:
  explicit ReaderListener(uint8_t index) : index_(index) {}
  void on_data_available(fdds::DataReader* reader) override
  {
    RawSample s;
    fdds::SampleInfo info;
    while(reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK)
    {
      if(!info.valid_data)
        continue;
      uint8_t head[5] = {index_, 0, 0, 0, 0};
      const auto n = static_cast<uint32_t>(s.bytes.size());
      for(int i = 0; i < 4; ++i)
        head[1 + i] = static_cast<uint8_t>(n >> (8 * i));
      std::lock_guard<std::mutex> lock(outMutex);
      if(!writeAll(STDOUT_FILENO, head, 5) || !writeAll(STDOUT_FILENO, s.bytes.data(), n))
        stopFlag = true;  // nobody reads our output any more
    }
  }

private:
  uint8_t index_;
};

class WriterListener : public fdds::DataWriterListener
{
public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override
  {
    matched = s.current_count;
  }
  std::atomic<int> matched{0};
};

}  // namespace

int main(int argc, char** argv)
{
  std::vector<std::string> pubSpecs, subSpecs;
  int domain = 0;
  std::string interface;
  int waitMatchMs = 0, lingerMs = 500, settleMs = 0;
  namespace cli = eeball::commandline;
  cli::CommandLine cl("ros2_cdr_pipe", kDescription,
                      "[--publish TOPIC=TYPE[@QOS]]... [--subscribe TOPIC=TYPE[@QOS]]... [options]");
  CLI::App& app = cl.app();
  app.footer("Exit codes: 0 stdin ended or SIGINT/SIGTERM; 1 DDS failure or a bad record; 2 usage error.");
  app.add_option("--publish", pubSpecs, "a topic to publish the records of stdin on (its index: the option's place)")
      ->type_name("TOPIC=TYPE[@QOS]")->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--subscribe", subSpecs, "a topic whose samples go to stdout")
      ->type_name("TOPIC=TYPE[@QOS]")->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  auto* domainOption = app.add_option("--domain", domain, "DDS domain (default ROS_DOMAIN_ID or 0)")
                           ->check(cli::integerIn(0, 232));
  app.add_option("--interface", interface, "UDPv4 only, on this interface (e.g. 127.0.0.1); default: Fast DDS's transports")
      ->type_name("ADDR");
  app.add_option("--wait-match-ms", waitMatchMs, "before reading stdin, wait up to MS for every publisher to match a reader")
      ->check(cli::integerIn(0, 3600000));
  app.add_option("--settle-ms", settleMs,
                 "after the match (or its timeout), wait this long before reading stdin: the other side may "
                 "discover our writers later than we discover its readers (default 0)")
      ->check(cli::integerIn(0, 3600000));
  app.add_option("--linger-ms", lingerMs, "after stdin ends, keep running this long (reliable data, late samples; default 500)")
      ->check(cli::integerIn(0, 3600000));
  if(const auto exit = cl.parse(argc, argv))
    return *exit;
  if(domainOption->count() == 0)
    try
    {
      domain = eeball::ros2::rosDomainFromEnvironment().value_or(0);
    }
    catch(const std::invalid_argument& e)
    {
      return cl.usageError(e.what());
    }
  std::vector<TopicSpec> pubs, subs;
  try
  {
    for(const auto& t : pubSpecs)
      pubs.push_back(parseSpec(t));
    for(const auto& t : subSpecs)
      subs.push_back(parseSpec(t));
  }
  catch(const std::exception& e)
  {
    return cl.usageError(e.what());
  }
  if(pubs.size() > 255 || subs.size() > 255)
    return cl.usageError("at most 255 topics each way");
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);

  fdds::DomainParticipantQos pq;
  pq.name("eeball_ros2_cdr_pipe");
  if(!interface.empty())
  {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back(interface);
    udp->sendBufferSize = udp->receiveBufferSize = 8 << 20;
    pq.transport().use_builtin_transports = false;
    pq.transport().user_transports.push_back(udp);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(domain, pq);
  if(!participant)
  {
    std::fprintf(stderr, "ros2_cdr_pipe: cannot create a participant on domain %d\n", domain);
    return 1;
  }
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  auto topicOf = [&](const TopicSpec& s) -> fdds::Topic* {
    if(!participant->find_type(s.type).empty() || fdds::TypeSupport(new RawType(s.type)).register_type(participant) ==
                                                    ReturnCode_t::RETCODE_OK)
    {
      if(auto* d = participant->lookup_topicdescription(ddsName(s.rosName)))
        return dynamic_cast<fdds::Topic*>(d);
      return participant->create_topic(ddsName(s.rosName), s.type, fdds::TOPIC_QOS_DEFAULT);
    }
    return nullptr;
  };
  std::vector<fdds::DataWriter*> writers;
  std::vector<std::unique_ptr<WriterListener>> writerListeners;
  for(const TopicSpec& s : pubs)
  {
    fdds::Topic* t = topicOf(s);
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    applyQos(q, s.qos);
    q.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;  // large samples go out in fragments
    writerListeners.push_back(std::make_unique<WriterListener>());
    fdds::DataWriter* w = t ? publisher->create_datawriter(t, q, writerListeners.back().get()) : nullptr;
    if(!w)
    {
      std::fprintf(stderr, "ros2_cdr_pipe: cannot publish %s as %s\n", s.rosName.c_str(), s.type.c_str());
      return 1;
    }
    writers.push_back(w);
  }
  std::vector<std::unique_ptr<ReaderListener>> readerListeners;
  for(std::size_t i = 0; i < subs.size(); ++i)
  {
    fdds::Topic* t = topicOf(subs[i]);
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    applyQos(q, subs[i].qos);
    readerListeners.push_back(std::make_unique<ReaderListener>(static_cast<uint8_t>(i)));
    if(!t || !subscriber->create_datareader(t, q, readerListeners.back().get()))
    {
      std::fprintf(stderr, "ros2_cdr_pipe: cannot subscribe %s as %s\n", subs[i].rosName.c_str(), subs[i].type.c_str());
      return 1;
    }
  }
  if(waitMatchMs > 0)
  {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(waitMatchMs);
    auto allMatched = [&] {
      for(auto& l : writerListeners)
        if(l->matched == 0)
          return false;
      return true;
    };
    while(!allMatched() && !stopFlag && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::fprintf(stderr, "ros2_cdr_pipe: %s\n", allMatched() ? "every publisher matched" : "not every publisher matched");
  }
  for(int waited = 0; waited < settleMs && !stopFlag; waited += 10)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // "ready" on both pipes: a record of index 255 and no bytes on stdout, a line on stderr; what
  // is written to stdin before it waits there (a burst could overrun the writers' keep-last history)
  {
    const uint8_t ready[5] = {255, 0, 0, 0, 0};
    std::lock_guard<std::mutex> lock(outMutex);
    writeAll(STDOUT_FILENO, ready, 5);
  }
  std::fprintf(stderr, "ros2_cdr_pipe: ready\n");
  int rc = 0;
  long published = 0;
  RawSample sample;
  while(!stopFlag)
  {
    uint8_t head[5];
    if(!readAll(STDIN_FILENO, head, 5))
      break;  // end of input
    uint32_t n = 0;
    for(int i = 0; i < 4; ++i)
      n |= static_cast<uint32_t>(head[1 + i]) << (8 * i);
    if(head[0] >= writers.size() || n < 4 || n > (64u << 20))
    {
      std::fprintf(stderr, "ros2_cdr_pipe: bad record (topic %u, %u bytes)\n", head[0], n);
      rc = 1;
      break;
    }
    sample.bytes.resize(n);
    if(!readAll(STDIN_FILENO, sample.bytes.data(), n))
      break;
    if(!writers[head[0]]->write(&sample))
      std::fprintf(stderr, "ros2_cdr_pipe: write on %s failed\n", pubs[head[0]].rosName.c_str());
    else
      ++published;
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(lingerMs);
  while(!stopFlag && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::fprintf(stderr, "ros2_cdr_pipe: published %ld samples\n", published);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return rc;
}
