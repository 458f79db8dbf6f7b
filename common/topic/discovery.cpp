#include "common/topic/discovery.hpp"

#include "common/shutdown.hpp"

#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <algorithm>
#include <tuple>

namespace tiago::topic {

using namespace std::chrono_literals;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using SteadyClock = std::chrono::steady_clock;

namespace {

/// What discovery tells of an endpoint; writers and readers alike.
template <class ProxyData> Endpoint endpoint_of(const ProxyData& data, bool writer) {
  Endpoint e;
  e.topic = data.topicName().to_string();
  e.type = data.typeName().to_string();
  e.writer = writer;
  e.reliable = data.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = data.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  e.participant = data.guid().guidPrefix;
  // An empty list is the default, XCDR1.
  const auto& encodings = data.m_qos.representation.m_value;
  e.plain_cdr = encodings.empty() || std::find(encodings.begin(), encodings.end(),
                                               fdds::XCDR_DATA_REPRESENTATION) != encodings.end();
  return e;
}

}  // namespace

void Discovery::on_publisher_discovery(fdds::DomainParticipant*, WriterDiscoveryInfo&& info) {
  if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) return update(info.info.guid(), std::nullopt);
  update(info.info.guid(), endpoint_of(info.info, true));
}

void Discovery::on_subscriber_discovery(fdds::DomainParticipant*, ReaderDiscoveryInfo&& info) {
  if (info.status == ReaderDiscoveryInfo::REMOVED_READER) return update(info.info.guid(), std::nullopt);
  update(info.info.guid(), endpoint_of(info.info, false));
}

void Discovery::update(const GUID_t& guid, std::optional<Endpoint> endpoint) {
  {
    std::lock_guard lock(mutex_);
    if (endpoint) endpoints_[guid] = std::move(*endpoint);
    else endpoints_.erase(guid);
  }
  changed_.notify_all();
}

void Discovery::ignore(const GuidPrefix_t& participant) {
  std::lock_guard lock(mutex_);
  ignored_ = participant;
}

bool Discovery::ignored(const Endpoint& e) const { return ignored_ && e.participant == *ignored_; }

std::vector<TopicSummary> Discovery::topics() const {
  std::lock_guard lock(mutex_);
  std::map<std::pair<std::string, std::string>, TopicSummary> by_name;
  for (const auto& [guid, e] : endpoints_) {
    if (ignored(e)) continue;
    auto& t = by_name[{e.topic, e.type}];
    t.topic = e.topic;
    t.type = e.type;
    ++(e.writer ? t.publishers : t.subscribers);
  }
  std::vector<TopicSummary> out;
  for (auto& [key, t] : by_name) out.push_back(std::move(t));
  return out;
}

std::vector<Endpoint> Discovery::on(const std::string& dds_topic, bool writers_only) const {
  std::lock_guard lock(mutex_);
  std::vector<Endpoint> out;
  for (const auto& [guid, e] : endpoints_)
    if ((e.writer || !writers_only) && e.topic == dds_topic && !ignored(e)) out.push_back(e);
  return out;
}

std::vector<Endpoint> Discovery::writers(const std::string& dds_topic) const { return on(dds_topic, true); }

std::vector<Endpoint> Discovery::wait_for(const std::string& dds_topic, bool writers_only,
                                          std::chrono::milliseconds timeout) const {
  const auto end = SteadyClock::now() + timeout;
  for (;;) {
    if (auto e = on(dds_topic, writers_only); !e.empty()) return e;
    const auto now = SteadyClock::now();
    if (now >= end || shutdown::requested()) return {};
    // Short slices: a stop request is seen promptly.
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::min<SteadyClock::duration>(end - now, 50ms));
  }
}

std::vector<Endpoint> Discovery::wait_for_writers(const std::string& dds_topic,
                                                  std::chrono::milliseconds timeout) const {
  return wait_for(dds_topic, true, timeout);
}

std::vector<Endpoint> Discovery::wait_for_endpoints(const std::string& dds_topic,
                                                    std::chrono::milliseconds timeout) const {
  return wait_for(dds_topic, false, timeout);
}

}  // namespace tiago::topic
