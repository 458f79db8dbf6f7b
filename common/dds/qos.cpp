#include "common/dds/qos.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace tiago::dds {
namespace fdds = eprosima::fastdds::dds;

namespace {

template <class DdsQos> void apply_common(const Qos& preset, DdsQos& qos) {
  if (preset.depth < 1) throw std::invalid_argument(fmt::format("QoS depth must be >= 1, got {}", preset.depth));
  qos.reliability().kind = preset.reliability == Qos::Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                             : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = preset.durability == Qos::Durability::kTransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                                : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = preset.depth;
  // Keep-last history bounds what a reader may hold; the resource limits
  // must not be smaller or the endpoint is refused.
  if (qos.resource_limits().max_samples_per_instance > 0 && qos.resource_limits().max_samples_per_instance < preset.depth)
    qos.resource_limits().max_samples_per_instance = preset.depth;
  // Fast DDS delivers samples of bounded types (rosgraph_msgs/Clock) by
  // data sharing, on a thread of its own, and the rest through the
  // shared-memory transport: then a tick's clock can overtake that tick's
  // compass, and lockstep runs stop repeating. One path keeps the order in
  // which one participant wrote its samples.
  qos.data_sharing().off();
}

}  // namespace

std::string Qos::describe() const {
  return fmt::format("{}, {}, keep last {}", reliability == Reliability::kReliable ? "reliable" : "best effort",
                     durability == Durability::kTransientLocal ? "transient local" : "volatile", depth);
}

void apply(const Qos& preset, fdds::DataWriterQos& qos) {
  apply_common(preset, qos);
  if (preset.reliability == Qos::Reliability::kReliable) {
    // Fast heartbeats: a reader learns that it missed a sample only from
    // one, and in lockstep no later sample comes to show the gap: a tick or
    // an acknowledgement lost on a lossy link stalls the run a period. At
    // 100 ms, 10 % loss between two hosts ran the mission at 0.1x real
    // time (tests/e2e/multihost.sh).
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 10'000'000);
  }
}

void apply(const Qos& preset, fdds::DataReaderQos& qos) { apply_common(preset, qos); }

}  // namespace tiago::dds
