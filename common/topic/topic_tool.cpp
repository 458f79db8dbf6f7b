#include "common/topic/topic_tool.hpp"

#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <deque>
#include <iostream>
#include <utility>

namespace tiago::topic {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

constexpr const char* kNodeName = "tiago_topic";

bool ok(ftypes::ReturnCode_t rc) { return rc == ftypes::ReturnCode_t::RETCODE_OK; }

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::max(0.0, seconds) * 1000.0));
}

// ---- subscriptions made at run time -----------------------------------------

/// A type support for any type, registered under the name on the wire and
/// matched by name only: samples are not decoded by Fast DDS. (Type
/// information made from a DynamicType differs from the generated one, and
/// a writer sending it would never match.)
class UndecodedType : public fdds::TopicDataType {
 public:
  explicit UndecodedType(const std::string& dds_type) {
    setName(dds_type.c_str());
    m_typeSize = 4096;  // initial payload buffers; larger samples grow them
    m_isGetKeyDefined = false;
    auto_fill_type_information(false);
    auto_fill_type_object(false);
  }
  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return std::uint32_t{0}; };
  }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

/// Takes samples of any type as their size only: hz counts them.
class CountingType : public UndecodedType {
 public:
  using UndecodedType::UndecodedType;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    *static_cast<std::uint32_t*>(data) = payload->length;
    return true;
  }
  void* createData() override { return new std::uint32_t(0); }
  void deleteData(void* data) override { delete static_cast<std::uint32_t*>(data); }
};

/// Takes samples of any type as their serialized bytes (encapsulation
/// header included), into a std::vector<std::uint8_t>: echo decodes them
/// with a SampleFormatter.
class RawType : public UndecodedType {
 public:
  using UndecodedType::UndecodedType;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    static_cast<std::vector<std::uint8_t>*>(data)->assign(payload->data, payload->data + payload->length);
    return true;
  }
  void* createData() override { return new std::vector<std::uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }
};

/// Writes samples of any type from their serialized bytes (a
/// std::vector<std::uint8_t>, encapsulation header included), as
/// SampleWriter makes them.
class EncodedType : public UndecodedType {
 public:
  using UndecodedType::UndecodedType;
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<const std::vector<std::uint8_t>*>(data);
    if (bytes.size() < 4 || payload->max_size < bytes.size()) return false;
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    payload->encapsulation = bytes[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto size = static_cast<const std::vector<std::uint8_t>*>(data)->size();
    return [size] { return static_cast<std::uint32_t>(size); };
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  void* createData() override { return new std::vector<std::uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }
};

/// The reader QoS that matches every writer seen: latched (reliable,
/// transient local) when all of them are, so that a latched topic shows its
/// stored sample; reliable when all are; best effort otherwise.
dds::Qos reader_qos(const std::vector<Endpoint>& writers) {
  const bool reliable = std::all_of(writers.begin(), writers.end(), [](const Endpoint& w) { return w.reliable; });
  const bool latched = reliable && std::all_of(writers.begin(), writers.end(),
                                               [](const Endpoint& w) { return w.transient_local; });
  if (latched) return {dds::Qos::Reliability::kReliable, dds::Qos::Durability::kTransientLocal, 10};
  if (reliable) return dds::Qos::reliable(10);
  return dds::Qos::sensor(10);
}

/// A reader made from a run-time type support; deleted before its listener.
class Reader {
 public:
  Reader(const dds::Node& node, const std::string& dds_topic, fdds::TypeSupport type, const dds::Qos& qos,
         fdds::DataReaderListener* listener)
      : participant_(node.shared()) {
    auto* topic = participant_->topic(dds_topic, type);
    auto rqos = participant_->subscriber()->get_default_datareader_qos();
    dds::apply(qos, rqos);
    reader_ = participant_->subscriber()->create_datareader(topic, rqos, listener);
    if (!reader_) throw dds::DdsError("cannot create a reader on '" + dds_topic + "' (" + qos.describe() + ")");
    log::debug("reading {} as {} ({})", dds_topic, type.get_type_name(), qos.describe());
  }
  ~Reader() {
    reader_->set_listener(nullptr);
    participant_->subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

 private:
  std::shared_ptr<dds::detail::Participant> participant_;
  fdds::DataReader* reader_{nullptr};
};

/// A writer made from a run-time type support.
class Writer {
 public:
  Writer(const dds::Node& node, const std::string& dds_topic, fdds::TypeSupport type, const dds::Qos& qos)
      : participant_(node.shared()) {
    auto* topic = participant_->topic(dds_topic, type);
    auto wqos = participant_->publisher()->get_default_datawriter_qos();
    dds::apply(qos, wqos);
    writer_ = participant_->publisher()->create_datawriter(topic, wqos);
    if (!writer_) throw dds::DdsError("cannot create a writer on '" + dds_topic + "' (" + qos.describe() + ")");
  }
  ~Writer() { participant_->publisher()->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  int matched() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  bool write(std::vector<std::uint8_t>& bytes) { return writer_->write(&bytes); }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    return ok(writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(timeout.count() / 1000.0)));
  }

 private:
  std::shared_ptr<dds::detail::Participant> participant_;
  fdds::DataWriter* writer_{nullptr};
};

/// The QoS policies a publisher can offer so that a reader does not match.
std::string policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID: return "durability";
    case fdds::DEADLINE_QOS_POLICY_ID: return "deadline";
    case fdds::OWNERSHIP_QOS_POLICY_ID: return "ownership";
    case fdds::LIVELINESS_QOS_POLICY_ID: return "liveliness";
    case fdds::RELIABILITY_QOS_POLICY_ID: return "reliability";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID: return "destination order";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID: return "data representation: XCDR2 only?";
    default: return fmt::format("policy {}", static_cast<int>(id));
  }
}

/// Warns once when a publisher's QoS keeps it from matching.
class WarningListener : public fdds::DataReaderListener {
 public:
  void on_requested_incompatible_qos(fdds::DataReader* reader, const fdds::RequestedIncompatibleQosStatus& s) override {
    if (!warned_.exchange(true))
      log::warn("a publisher of '{}' offers QoS incompatible with this reader ({}); it is not shown",
                user_topic(reader->get_topicdescription()->get_name()), policy_name(s.last_policy_id));
  }

 private:
  std::atomic<bool> warned_{false};
};

/// Decodes and formats samples on the DDS thread; echo() prints them.
class EchoListener : public WarningListener {
 public:
  EchoListener(SampleFormatter formatter, std::size_t max_items)
      : formatter_(std::move(formatter)), max_items_(max_items) {}

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (ok(reader->take_next_sample(&bytes_, &info))) {
      if (!info.valid_data) continue;
      std::string text;
      try {
        text = formatter_.format(bytes_.data(), bytes_.size(), max_items_);
      } catch (const TopicError& e) {
        if (failures_++ == 0)
          log::warn("a sample on '{}' cannot be decoded ({}); it is not shown (later ones: at debug level)",
                    user_topic(reader->get_topicdescription()->get_name()), e.what());
        else
          log::debug("sample not decoded ({}), {} so far", e.what(), failures_);
        continue;
      }
      {
        std::lock_guard lock(mutex_);
        samples_.push_back(std::move(text));
      }
      arrived_.notify_one();
    }
  }

  /// The next formatted sample, waiting up to `timeout`.
  std::optional<std::string> next(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!arrived_.wait_for(lock, timeout, [&] { return !samples_.empty(); })) return std::nullopt;
    auto s = std::move(samples_.front());
    samples_.pop_front();
    return s;
  }

 private:
  const SampleFormatter formatter_;
  const std::size_t max_items_;
  std::vector<std::uint8_t> bytes_;  // of the sample taken; its capacity is kept
  std::size_t failures_{0};
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<std::string> samples_;
};

/// Records when each sample arrives.
class HzListener : public WarningListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    std::uint32_t size{};
    fdds::SampleInfo info;
    while (ok(reader->take_next_sample(&size, &info))) {
      if (!info.valid_data) continue;
      const auto now = SteadyClock::now();
      std::lock_guard lock(mutex_);
      arrivals_.push_back(now);
    }
  }

  /// The arrivals since the last call.
  std::vector<SteadyClock::time_point> take() {
    std::lock_guard lock(mutex_);
    return std::exchange(arrivals_, {});
  }

 private:
  std::mutex mutex_;
  std::vector<SteadyClock::time_point> arrivals_;
};

dds::NodeOptions node_options(Discovery& discovery) {
  dds::NodeOptions options;
  options.listener = &discovery;
  return options;
}

/// The tool's participant, and what discovery shows of the others.
struct Tool {
  Tool() : node(kNodeName, node_options(discovery)) { discovery.ignore(node.participant()->guid().guidPrefix); }
  Discovery discovery;  // first: the node reports to it from the start
  dds::Node node;
};

/// The project type `dds_type` of `dds_topic`, for `what` ("decode").
/// @throws TopicError if it is not one of the project's types.
ftypes::DynamicType_ptr project_type_of(const std::string& dds_topic, const std::string& dds_type,
                                        const std::string& what) {
  auto type = project_type(dds_type);
  if (!type)
    throw TopicError(fmt::format("'{}' has type {}, which is not one of the project's types (idl/*.idl): tiago_topic "
                                 "cannot {} it",
                                 user_topic(dds_topic), dds_type, what));
  return type;
}

/// The writers of `dds_topic`, waiting up to `wait_s`.
/// @throws TopicError if none appears (and no stop was requested).
std::vector<Endpoint> find_writers(const Discovery& discovery, const std::string& dds_topic, double wait_s) {
  auto writers = discovery.wait_for_writers(dds_topic, to_ms(wait_s));
  if (writers.empty() && !shutdown::requested())
    throw TopicError(fmt::format("no publisher of '{}' within {} s (`tiago_topic list` shows the topics; is "
                                 "TIAGO_DOMAIN_ID the stack's?)",
                                 user_topic(dds_topic), wait_s));
  // Fast DDS 2.9 matches no writer that offers only XCDR2: a reader
  // would wait for it in silence.
  const auto xcdr2 = std::erase_if(writers, [](const Endpoint& w) { return !w.plain_cdr; });
  if (xcdr2 > 0 && writers.empty())
    throw TopicError(fmt::format("the {} publisher(s) of '{}' write XCDR2 only, which Fast DDS 2.9 and tiago_topic "
                                 "cannot read: make them offer XCDR1 (plain CDR, ROS 2's encoding)",
                                 xcdr2, user_topic(dds_topic)));
  if (xcdr2 > 0)
    log::warn("{} publisher(s) of '{}' write XCDR2 only and are not shown (tiago_topic reads XCDR1)", xcdr2,
              user_topic(dds_topic));
  for (const auto& w : writers)
    if (w.type != writers.front().type)
      log::warn("publishers of '{}' disagree on the type ({} and {}); using {}", user_topic(dds_topic),
                writers.front().type, w.type, writers.front().type);
  return writers;
}

}  // namespace

std::string user_topic(const std::string& dds_topic) {
  return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(3) : dds_topic;
}

std::string dds_type_name(const std::string& type) {
  if (type.find("::") != std::string::npos) return type;
  const auto first = type.find('/'), last = type.rfind('/');
  if (first == std::string::npos || first == last || first == 0 || last + 1 == type.size() ||
      type.find('/', first + 1) != last)
    throw TopicError(fmt::format("type '{}' is neither package/msg/Name (ROS 2) nor package::msg::dds_::Name_ (DDS)",
                                 type));
  return fmt::format("{}::{}::dds_::{}_", type.substr(0, first), type.substr(first + 1, last - first - 1),
                     type.substr(last + 1));
}

std::optional<RateStats> rate_stats(const std::vector<double>& arrivals, std::optional<double> previous) {
  std::vector<double> intervals;
  std::optional<double> last = previous;
  for (double t : arrivals) {
    if (last) intervals.push_back(t - *last);
    last = t;
  }
  if (intervals.empty()) return std::nullopt;
  RateStats s;
  s.messages = arrivals.size();
  const double n = static_cast<double>(intervals.size());
  const double mean = std::accumulate(intervals.begin(), intervals.end(), 0.0) / n;
  s.rate = mean > 0 ? 1.0 / mean : std::numeric_limits<double>::infinity();
  const auto [lo, hi] = std::minmax_element(intervals.begin(), intervals.end());
  s.min_s = *lo;
  s.max_s = *hi;
  double var = 0;
  for (double x : intervals) var += (x - mean) * (x - mean);
  s.std_dev_s = std::sqrt(var / n);
  return s;
}

// ---- the subcommands ------------------------------------------------------

int list(const ListOptions& options, std::ostream& out) {
  Tool tool;
  auto& [discovery, node] = tool;
  shutdown::wait_for(to_ms(options.wait_s));
  const auto topics = discovery.topics();
  if (topics.empty()) {
    out << fmt::format("# no topics on domain {} after {} s of discovery\n", node.domain(), options.wait_s);
    return 0;
  }
  std::size_t name_w = 5, type_w = 4;  // "TOPIC", "TYPE"
  for (const auto& t : topics) {
    name_w = std::max(name_w, user_topic(t.topic).size());
    type_w = std::max(type_w, t.type.size());
  }
  out << fmt::format("# {} topic{} on domain {}; names without ROS 2's \"rt/\" prefix\n", topics.size(),
                     topics.size() == 1 ? "" : "s", node.domain());
  out << fmt::format("{:<{}}  {:<{}}  {:>10}  {:>11}\n", "TOPIC", name_w, "TYPE", type_w, "PUBLISHERS", "SUBSCRIBERS");
  for (const auto& t : topics)
    out << fmt::format("{:<{}}  {:<{}}  {:>10}  {:>11}\n", user_topic(t.topic), name_w, t.type, type_w, t.publishers,
                       t.subscribers);
  out << std::flush;
  return 0;
}

int echo(const EchoOptions& options, std::ostream& out) {
  Tool tool;
  auto& [discovery, node] = tool;
  const auto topic = dds::ros_topic(options.topic);
  const auto writers = find_writers(discovery, topic, options.wait_s);
  if (writers.empty()) return 0;  // stopped while waiting
  const auto& dds_type = writers.front().type;
  const auto type = project_type_of(topic, dds_type, "decode");
  std::optional<SampleFormatter> formatter;
  try {
    formatter.emplace(type);
  } catch (const TopicError&) {
    throw TopicError(fmt::format("'{}' has type {}, which is not a struct: tiago_topic cannot decode it",
                                 user_topic(topic), dds_type));
  }
  EchoListener listener(std::move(*formatter), options.max_items);
  Reader reader(node, topic, fdds::TypeSupport(new RawType(dds_type)), reader_qos(writers), &listener);
  for (int printed = 0; !shutdown::requested() && (options.count == 0 || printed < options.count);) {
    if (auto text = listener.next(100ms)) {
      out << *text << "---\n" << std::flush;
      ++printed;
    }
  }
  return 0;
}

int hz(const HzOptions& options, std::ostream& out) {
  Tool tool;
  auto& [discovery, node] = tool;
  const auto topic = dds::ros_topic(options.topic);
  const auto writers = find_writers(discovery, topic, options.wait_s);
  if (writers.empty()) return 0;  // stopped while waiting
  HzListener listener;
  Reader reader(node, topic, fdds::TypeSupport(new CountingType(writers.front().type)), reader_qos(writers),
                &listener);
  // Windows start at the first message; what arrived with it (a latched
  // backlog) is not timed.
  std::vector<SteadyClock::time_point> first;
  while (first.empty()) {
    if (shutdown::wait_for(20ms)) return 0;
    first = listener.take();
  }
  const auto t0 = first.front();
  const auto seconds = [&](SteadyClock::time_point t) { return std::chrono::duration<double>(t - t0).count(); };
  std::optional<double> previous = seconds(first.back());
  const auto window = std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(options.window_s));
  for (int n = 1; options.count == 0 || n <= options.count; ++n) {
    if (shutdown::wait_for(std::chrono::duration_cast<std::chrono::milliseconds>(t0 + n * window - SteadyClock::now())))
      break;
    std::vector<double> arrivals;
    for (const auto& t : listener.take()) arrivals.push_back(seconds(t));
    if (const auto s = rate_stats(arrivals, previous)) {
      out << fmt::format("average rate: {:.3f} msg/s\n\tmin: {:.4f}s max: {:.4f}s std dev: {:.5f}s window: {} msgs in "
                         "{} s\n",
                         s->rate, s->min_s, s->max_s, s->std_dev_s, s->messages, options.window_s);
    } else {
      out << "no new messages\n";
    }
    out << std::flush;
    if (!arrivals.empty()) previous = arrivals.back();
  }
  return 0;
}

int pub(const PubOptions& options, std::ostream& out) {
  Tool tool;
  auto& [discovery, node] = tool;
  const auto topic = dds::ros_topic(options.topic);
  std::string dds_type = options.type.empty() ? std::string() : dds_type_name(options.type);
  if (dds_type.empty()) {
    const auto seen = discovery.wait_for_endpoints(topic, to_ms(options.wait_s));
    if (seen.empty()) {
      if (shutdown::requested()) return 0;
      throw TopicError(fmt::format("nobody reads or writes '{}' within {} s: give its type with --type "
                                   "package/msg/Name",
                                   user_topic(topic), options.wait_s));
    }
    dds_type = seen.front().type;
  }
  auto bytes = SampleWriter(project_type_of(topic, dds_type, "write")).serialize(options.message);
  // Reliable, keeping the last 10 (as ROS 2 publishes by default: a burst
  // is not thinned before the readers acknowledge it), and transient local
  // if a reader seen so far asks for it (a latched topic).
  const auto endpoints = discovery.wait_for_endpoints(topic, 0ms);
  const bool latched =
      std::any_of(endpoints.begin(), endpoints.end(), [](const Endpoint& e) { return !e.writer && e.transient_local; });
  Writer writer(node, topic, fdds::TypeSupport(new EncodedType(dds_type)),
                latched ? dds::Qos::latched(10) : dds::Qos::reliable(10));
  // A reader that accepts XCDR2 only is matched by a Fast DDS 2.9 writer
  // all the same, and drops every XCDR1 sample it gets: once such readers
  // have been the only ones for a second, that is said rather than
  // published into the void.
  const auto readers = [&] {
    std::pair<int, int> plain_xcdr2{0, 0};
    for (const auto& e : discovery.wait_for_endpoints(topic, 0ms))
      if (!e.writer) ++(e.plain_cdr ? plain_xcdr2.first : plain_xcdr2.second);
    return plain_xcdr2;
  };
  const auto until = SteadyClock::now() + to_ms(options.wait_s);
  constexpr auto kNever = SteadyClock::time_point::max();
  auto only_xcdr2_since = kNever;
  int xcdr2 = 0;
  for (;;) {
    const auto now = SteadyClock::now();
    const auto [plain, only_xcdr2] = readers();
    xcdr2 = only_xcdr2;
    if (writer.matched() > 0 && (plain > 0 || xcdr2 == 0)) break;
    if (plain > 0 || xcdr2 == 0) only_xcdr2_since = kNever;
    else if (only_xcdr2_since == kNever) only_xcdr2_since = now;
    if (only_xcdr2_since != kNever && (now - only_xcdr2_since >= 1s || now >= until))
      throw TopicError(fmt::format("the {} subscriber(s) of '{}' read XCDR2 only, which Fast DDS 2.9 and tiago_topic "
                                   "cannot write: make them accept XCDR1 (plain CDR, ROS 2's encoding); nothing was "
                                   "published",
                                   xcdr2, user_topic(topic)));
    if (now >= until)
      throw TopicError(fmt::format("no subscriber of '{}' matched within {} s: nothing was published",
                                   user_topic(topic), options.wait_s));
    if (shutdown::wait_for(20ms)) return 0;
  }
  if (xcdr2 > 0)
    log::warn("{} subscriber(s) of '{}' read XCDR2 only and get nothing of this (tiago_topic writes XCDR1)", xcdr2,
              user_topic(topic));
  const auto period = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(1.0 / options.rate_hz));
  for (int n = 1; options.count == 0 || n <= options.count; ++n) {
    if (!writer.write(bytes)) throw TopicError(fmt::format("DDS refused message #{} on '{}'", n, user_topic(topic)));
    out << fmt::format("publishing #{} on {}\n", n, user_topic(topic)) << std::flush;
    if (n == options.count) break;
    if (shutdown::wait_for(period)) break;
  }
  // What was written reaches the readers before the writer goes.
  if (!writer.wait_for_acknowledgments(2s)) log::warn("not every subscriber acknowledged the messages within 2 s");
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{
      "Lists, prints, times and publishes the DDS topics of the stack, like `ros2 topic`. Domain from "
      "TIAGO_DOMAIN_ID, transport from TIAGO_DDS_PROFILE (default shm). Topic names are given and shown without ROS 2's \"rt/\" prefix (given "
      "with it, they are accepted too)."};
  app.require_subcommand(1);

  ListOptions list_options;
  auto* list_cmd = app.add_subcommand(
      "list", "discover for --wait seconds, then print each topic with its DDS type and its numbers of publishers and "
              "subscribers (this tool's own left out)");
  list_cmd->add_option("--wait", list_options.wait_s, "seconds of discovery")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();

  EchoOptions echo_options;
  auto* echo_cmd = app.add_subcommand(
      "echo", "print the messages of TOPIC as YAML-like text, each followed by ---, until --count messages or SIGINT");
  echo_cmd->add_option("topic", echo_options.topic, "the topic, e.g. scan")->required();
  bool once = false;
  auto* once_flag = echo_cmd->add_flag("--once", once, "exit after the first message");
  echo_cmd->add_option("--count", echo_options.count, "exit after N messages")
      ->check(CLI::PositiveNumber)
      ->excludes(once_flag);
  echo_cmd->add_option("--wait", echo_options.wait_s, "seconds to wait for a publisher of TOPIC")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  echo_cmd->add_option("--max-items", echo_options.max_items,
                       "sequences and arrays longer than this are summarised as [N items] and their first values")
      ->capture_default_str();

  HzOptions hz_options;
  auto* hz_cmd = app.add_subcommand(
      "hz", "print the message rate of TOPIC (messages/s by the wall clock, not simulation time) and the min, max and "
            "standard deviation of the intervals, once per --window");
  hz_cmd->add_option("topic", hz_options.topic, "the topic, e.g. scan")->required();
  hz_cmd->add_option("--window", hz_options.window_s, "seconds of wall time per report")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  hz_cmd->add_option("--count", hz_options.count, "exit after N windows (default: until SIGINT)")
      ->check(CLI::PositiveNumber);
  hz_cmd->add_option("--wait", hz_options.wait_s, "seconds to wait for a publisher of TOPIC")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();

  PubOptions pub_options;
  auto* pub_cmd = app.add_subcommand(
      "pub", "publish MESSAGE (YAML, e.g. '{left: 1.0, right: 1.0}') on TOPIC at --rate until --count messages or "
             "SIGINT, once a subscriber matches; the type is the one its readers or writers have, or --type");
  pub_cmd->add_option("topic", pub_options.topic, "the topic, e.g. cmd/wheels")->required();
  pub_cmd->add_option("message", pub_options.message, "the message as YAML; members left out are 0, false or empty")
      ->required();
  pub_cmd->add_option("--type", pub_options.type, "the message type, e.g. tiago_msgs/msg/WheelSpeeds");
  bool pub_once = false;
  auto* pub_once_flag = pub_cmd->add_flag("--once", pub_once, "publish one message and exit");
  pub_cmd->add_option("--count", pub_options.count, "exit after N messages (default: until SIGINT)")
      ->check(CLI::PositiveNumber)
      ->excludes(pub_once_flag);
  pub_cmd->add_option("--rate", pub_options.rate_hz, "messages per second (wall time)")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  pub_cmd->add_option("--wait", pub_options.wait_s, "seconds to wait for the topic's readers")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();

  tiago::parse_cli(app, argc, argv);
  if (once) echo_options.count = 1;
  if (pub_once) pub_options.count = 1;
  return tiago::run_main("tiago_topic", [&] {
    try {
      if (*list_cmd) return list(list_options, std::cout);
      if (*echo_cmd) return echo(echo_options, std::cout);
      if (*hz_cmd) return hz(hz_options, std::cout);
      if (*pub_cmd) return pub(pub_options, std::cout);
      return kExitUsage;
    } catch (const TopicError& e) {
      log::error("{}", e.what());
      return kExitFailure;
    }
  });
}
}  // namespace tiago::topic
