#pragma once
/// @file
/// QoS presets. Endpoints are configured by intent (sensor stream, command,
/// latched state), not by raw DDS policies; the mapping lives in apply().
/// Transports and participant settings come from the XML profiles in
/// deploy/dds/, never from here.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <string>

namespace tiago::dds {

struct Qos {
  enum class Reliability { kBestEffort, kReliable };
  enum class Durability { kVolatile, kTransientLocal };

  Reliability reliability{Reliability::kReliable};
  Durability durability{Durability::kVolatile};
  int depth{10};  ///< keep-last history depth, >= 1

  /// Sensor streams (scan, images, pose): best effort, keep last `depth`.
  /// A late or slow reader gets the newest data, never old data.
  static Qos sensor(int depth = 2) { return {Reliability::kBestEffort, Durability::kVolatile, depth}; }
  /// Commands and state (cmd/*, clock, detections, requests): reliable.
  static Qos reliable(int depth = 10) { return {Reliability::kReliable, Durability::kVolatile, depth}; }
  /// Latched data (map, cspace, results): reliable and transient local, so a
  /// reader that joins late receives the newest `depth` samples at once.
  static Qos latched(int depth = 1) { return {Reliability::kReliable, Durability::kTransientLocal, depth}; }

  std::string describe() const;
};

/// Sets reliability, durability and history of `qos` from the preset,
/// leaving every other policy as the XML profile set it. Liveliness keeps
/// DDS's default, as ROS 2 does (automatic, infinite lease), so that a
/// writer with ROS 2's default QoS matches our readers; a dead publisher is
/// noticed by its participant's lease instead (1.5 s, deploy/dds): its
/// endpoints unmatch.
/// @throws std::invalid_argument if preset.depth < 1.
void apply(const Qos& preset, eprosima::fastdds::dds::DataWriterQos& qos);
void apply(const Qos& preset, eprosima::fastdds::dds::DataReaderQos& qos);

}  // namespace tiago::dds
