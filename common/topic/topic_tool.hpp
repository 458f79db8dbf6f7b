#pragma once
/// @file
/// The logic of tiago_topic, a `ros2 topic` for the stack without ROS:
/// `list` what discovery sees on the domain, `echo` the messages of a topic
/// as YAML-like text, `hz` their rate, and `pub` a message given as YAML. A topic's type name comes from
/// discovery of its publishers; the messages are taken as serialized bytes
/// and decoded by SampleFormatter, guided by DynamicTypes built from the
/// project's own generated type objects (idl/, compiled with -typeobject),
/// because type discovery at run time is broken for nested types in Fast
/// DDS 2.9. (Not into DynamicData: Fast DDS 2.9 makes an object per element
/// of a sequence, and a camera image took a minute.) Topic names are given
/// and shown without ROS 2's "rt/" prefix.

#include "common/topic/cdr.hpp"
#include "common/topic/discovery.hpp"

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace tiago::topic {

/// "rt/scan" -> "scan"; other DDS topic names ("rq/planRequest") unchanged.
std::string user_topic(const std::string& dds_topic);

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

struct PubOptions {
  std::string topic;     ///< with or without "rt/"
  std::string message;   ///< YAML, as `ros2 topic pub` takes it: "{left: 1.0, right: 1.0}"
  std::string type;      ///< "tiago_msgs/msg/WheelSpeeds"; empty: the type its readers or writers have
  double rate_hz{1.0};   ///< messages per second of wall time
  int count{0};          ///< exit after this many messages; 0: until SIGINT
  double wait_s{5.0};    ///< for a reader or writer of the topic to appear, and for a reader to match
};

/// "tiago_msgs/msg/WheelSpeeds" -> "tiago_msgs::msg::dds_::WheelSpeeds_", the
/// DDS name of a ROS 2 type; a name already in DDS form is returned as it is.
/// @throws TopicError for a name of neither form.
std::string dds_type_name(const std::string& type);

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

/// `tiago_topic pub`: writes the message on the topic once a reader
/// matches, reliable with a history of 10 (transient local if a reader seen
/// asks for it); one line per message on `out`.
/// @throws TopicError if the type is unknown or not a project type, the
/// message does not fit it, or no reader matches within the wait.
int pub(const PubOptions& options, std::ostream& out);

/// The whole command line of tiago_topic (CLI11, tiago::run_main).
int run(int argc, char** argv);

}  // namespace tiago::topic
