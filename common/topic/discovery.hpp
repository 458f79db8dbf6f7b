#pragma once
/// @file
/// What DDS discovery tells tiago_topic of the domain: every reader and
/// writer, by topic and type, with the QoS a reader needs to match them.

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/Guid.h>

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tiago::topic {

namespace fdds = eprosima::fastdds::dds;

/// One endpoint that discovery reported.
struct Endpoint {
  std::string topic;  ///< DDS topic name, "rt/scan"
  std::string type;   ///< DDS type name
  bool writer{false};
  bool reliable{false};
  bool transient_local{false};  ///< transient local or stronger durability
  /// Offers plain CDR (XCDR1), the encoding Fast DDS 2.9 and tiago_topic
  /// read; false for a writer that offers only XCDR2 (Cyclone DDS can).
  bool plain_cdr{true};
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

  /// The same for any endpoint, reader or writer: every endpoint on the
  /// topic once one is seen.
  std::vector<Endpoint> wait_for_endpoints(const std::string& dds_topic, std::chrono::milliseconds timeout) const;

 private:
  void update(const eprosima::fastrtps::rtps::GUID_t& guid, std::optional<Endpoint> endpoint);
  /// The endpoints on `dds_topic`, writers only if `writers_only`.
  std::vector<Endpoint> on(const std::string& dds_topic, bool writers_only) const;
  std::vector<Endpoint> wait_for(const std::string& dds_topic, bool writers_only,
                                 std::chrono::milliseconds timeout) const;
  bool ignored(const Endpoint& e) const;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<eprosima::fastrtps::rtps::GUID_t, Endpoint> endpoints_;
  std::optional<eprosima::fastrtps::rtps::GuidPrefix_t> ignored_;
};

}  // namespace tiago::topic
