#pragma once
/// @file
/// The logic of tiago_topic, a `ros2 topic` for the stack without ROS:
/// `list` what discovery sees on the domain, `echo` the messages of a topic
/// as YAML-like text, and `hz` their rate. A topic's type name comes from
/// discovery of its publishers; the messages are taken as serialized bytes
/// and decoded by SampleFormatter, guided by DynamicTypes built from the
/// project's own generated type objects (idl/, compiled with -typeobject),
/// because type discovery at run time is broken for nested types in Fast
/// DDS 2.9. (Not into DynamicData: Fast DDS 2.9 makes an object per element
/// of a sequence, and a camera image took a minute.) Topic names are given
/// and shown without ROS 2's "rt/" prefix.

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <fastrtps/types/DynamicTypePtr.h>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tiago::topic {

namespace fdds = eprosima::fastdds::dds;
namespace ftypes = eprosima::fastrtps::types;

/// A failure to report to the user as it is (unknown topic, foreign type).
class TopicError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// "rt/scan" -> "scan"; other DDS topic names ("rq/planRequest") unchanged.
std::string user_topic(const std::string& dds_topic);

/// The name the generated type objects are registered under for a DDS type
/// name: "sensor_msgs::msg::dds_::LaserScan_" -> "sensor_msgs::msg::LaserScan".
/// Names not in the ROS 2 form are returned unchanged.
std::string type_object_name(const std::string& dds_type);

/// The DynamicType of a project type given its DDS type name, built from
/// the compiled complete type objects; null if it is not a project type.
ftypes::DynamicType_ptr project_type(const std::string& dds_type);

/// Renders serialized samples of one type as YAML-like text: one
/// `key: value` line per member, nested structs indented by two spaces,
/// sequences and arrays of more than `max_items` elements summarised as
/// `[N items] v0, v1, ..., ...`, enums by name, strings quoted where YAML
/// would read them as something else.
///
/// The bytes are decoded directly, guided by the type's layout (compiled
/// once, at construction): only the values shown are read, and the rest of
/// a sequence of primitives is stepped over by arithmetic, so a camera image
/// costs no more than a small message. The encoding is that of Fast DDS 2.9:
/// the 4-byte encapsulation header, then classic CDR (XCDR1).
class SampleFormatter {
 public:
  /// @throws TopicError if `type` is not a struct.
  explicit SampleFormatter(const ftypes::DynamicType_ptr& type);
  ~SampleFormatter();
  SampleFormatter(SampleFormatter&&) noexcept;
  SampleFormatter& operator=(SampleFormatter&&) noexcept;

  /// The text of the sample serialized in `cdr[0, size)`, encapsulation
  /// header included (a SerializedPayload_t's data and length).
  /// @throws TopicError if the bytes end before the type does or are not
  /// plain CDR.
  std::string format(const std::uint8_t* cdr, std::size_t size, std::size_t max_items) const;

 private:
  struct Layouts;
  std::unique_ptr<const Layouts> layouts_;
};

/// SampleFormatter(type).format(cdr) for a one-off; "<not a struct>\n" if
/// `type` is not a struct.
/// @throws TopicError as SampleFormatter::format.
std::string format_sample(const std::vector<std::uint8_t>& cdr, const ftypes::DynamicType_ptr& type,
                          std::size_t max_items);

/// One window of `hz`: the rate and the spread of the intervals between
/// messages.
struct RateStats {
  double rate{0};       ///< messages/s: 1 / mean interval
  double min_s{0};      ///< shortest interval, s
  double max_s{0};      ///< longest interval, s
  double std_dev_s{0};  ///< standard deviation of the intervals, s
  std::size_t messages{0};  ///< messages that arrived in the window
};

/// The statistics of the messages that arrived at `arrivals` (s, in order);
/// `previous`, the arrival just before the window, closes the first
/// interval. Nullopt when there is no interval at all.
std::optional<RateStats> rate_stats(const std::vector<double>& arrivals, std::optional<double> previous);

/// One endpoint that discovery reported.
struct Endpoint {
  std::string topic;  ///< DDS topic name, "rt/scan"
  std::string type;   ///< DDS type name
  bool writer{false};
  bool reliable{false};
  bool transient_local{false};  ///< transient local or stronger durability
  eprosima::fastrtps::rtps::GuidPrefix_t participant;
};

/// What discovery saw of one (topic, type) pair.
struct TopicSummary {
  std::string topic;  ///< DDS topic name
  std::string type;   ///< DDS type name
  int publishers{0};
  int subscribers{0};
};

/// Collects the readers and writers discovery reports; give it to
/// tiago::dds::NodeOptions::listener. Endpoints of the participant named by
/// ignore() (the tool's own) are left out of every answer.
class Discovery : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(fdds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

  /// Leaves out the endpoints of this participant.
  void ignore(const eprosima::fastrtps::rtps::GuidPrefix_t& participant);

  /// Every topic seen, sorted by name then type.
  std::vector<TopicSummary> topics() const;

  /// The writers on `dds_topic` right now.
  std::vector<Endpoint> writers(const std::string& dds_topic) const;

  /// Waits up to `timeout` of wall time for a writer on `dds_topic`; its
  /// writers (empty after a timeout or a stop request).
  std::vector<Endpoint> wait_for_writers(const std::string& dds_topic, std::chrono::milliseconds timeout) const;

 private:
  void update(const eprosima::fastrtps::rtps::GUID_t& guid, std::optional<Endpoint> endpoint);
  bool ignored(const Endpoint& e) const;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<eprosima::fastrtps::rtps::GUID_t, Endpoint> endpoints_;
  std::optional<eprosima::fastrtps::rtps::GuidPrefix_t> ignored_;
};

struct ListOptions {
  double wait_s{1.5};  ///< discovery time before printing
};

struct EchoOptions {
  std::string topic;        ///< with or without "rt/"
  int count{0};             ///< exit after this many messages; 0: until SIGINT
  double wait_s{5.0};       ///< for a publisher to appear
  std::size_t max_items{8};  ///< longer sequences are summarised
};

struct HzOptions {
  std::string topic;    ///< with or without "rt/"
  double window_s{1.0};  ///< one report per window of wall time
  int count{0};         ///< exit after this many windows; 0: until SIGINT
  double wait_s{5.0};   ///< for a publisher to appear
};

/// `tiago_topic list`: one line per topic on `out`. Returns the exit code.
/// @throws tiago::dds::DdsError, tiago::config::ConfigError as tiago::dds::Node.
int list(const ListOptions& options, std::ostream& out);

/// `tiago_topic echo`: prints messages on `out`, each followed by "---".
/// @throws TopicError if no publisher appears or its type is not a project type.
int echo(const EchoOptions& options, std::ostream& out);

/// `tiago_topic hz`: prints the rate once per window. Messages are only
/// counted, not decoded, so any type works.
/// @throws TopicError if no publisher appears.
int hz(const HzOptions& options, std::ostream& out);

/// The whole command line of tiago_topic (CLI11, tiago::run_main).
int run(int argc, char** argv);

}  // namespace tiago::topic
