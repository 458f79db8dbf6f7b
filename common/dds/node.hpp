#pragma once
/// @file
/// A small typed API over Fast DDS 2.9. A Node is one DomainParticipant,
/// created from a named transport profile (deploy/dds/<profile>.xml) on the
/// domain given by TIAGO_DOMAIN_ID. It makes typed publishers and
/// subscribers on ROS 2-style topics: `node.publisher<sensor_msgs::msg::
/// LaserScan>("scan", Qos::sensor())` writes on "rt/scan" with the
/// registered type "sensor_msgs::msg::dds_::LaserScan_".
///
/// Endpoints share ownership of the participant: they may outlive the Node
/// object, and the participant is deleted (leaving nothing in /dev/shm)
/// when the last of them goes.

#include "common/dds/qos.hpp"

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

namespace tiago::dds {

namespace fdds = eprosima::fastdds::dds;

/// Maps a generated message type to its generated PubSubType. Specialised
/// for every project type in common/dds/types.hpp.
template <class T> struct TypeSupport;

/// A DDS entity could not be created (bad profile, incompatible settings).
class DdsError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct NodeOptions {
  /// Transport profile: "shm" (shared memory only, one machine), "udp"
  /// (several machines), "discovery_client" (a discovery server), or a path
  /// to a Fast DDS XML file NAME.xml whose participant profile is "tiago_NAME".
  /// Empty: TIAGO_DDS_PROFILE, else "shm".
  std::string profile;
  /// DDS domain; unset: TIAGO_DOMAIN_ID, else 0.
  std::optional<int> domain;
  /// Told of discovered participants, readers and writers from the moment
  /// the participant exists (Fast DDS calls these whatever the status mask);
  /// entity status callbacks are not routed to it. Must outlive the Node.
  fdds::DomainParticipantListener* listener{nullptr};
};

/// The DDS domain from TIAGO_DOMAIN_ID (0 when unset).
/// @throws tiago::config::ConfigError if it is not an integer in 0..232.
int domain_from_env();

/// The XML file a profile name stands for (see NodeOptions::profile).
/// @throws tiago::config::ConfigError if the file does not exist.
std::string profile_file(const std::string& profile);

/// "scan" -> "rt/scan" (ROS 2's prefix for topics on DDS).
std::string ros_topic(const std::string& name);

namespace detail {

/// One participant and its DDS publisher/subscriber, shared by the Node and
/// every endpoint made from it.
class Participant {
 public:
  Participant(const std::string& name, const NodeOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The topic for `name` (created on first use), with `type` registered.
  fdds::Topic* topic(const std::string& name, fdds::TypeSupport type);

  fdds::DomainParticipant* participant() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  const std::string& name() const { return name_; }
  const std::string& profile() const { return profile_; }
  int domain() const { return domain_; }

 private:
  std::string name_;
  std::string profile_;
  int domain_{0};
  fdds::DomainParticipant* participant_{nullptr};
  fdds::Publisher* publisher_{nullptr};
  fdds::Subscriber* subscriber_{nullptr};
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
};

}  // namespace detail

/// Writes messages of type T on one topic.
template <class T> class Publisher {
 public:
  Publisher(std::shared_ptr<detail::Participant> p, const std::string& topic, const Qos& qos)
      : participant_(std::move(p)), topic_(topic) {
    fdds::TypeSupport type(new typename TypeSupport<T>::type());
    auto* t = participant_->topic(ros_topic(topic), type);
    auto wqos = participant_->publisher()->get_default_datawriter_qos();
    apply(qos, wqos);
    writer_ = participant_->publisher()->create_datawriter(t, wqos, &listener_, fdds::StatusMask::publication_matched());
    if (!writer_) throw DdsError("cannot create a writer on '" + topic + "' (" + qos.describe() + ")");
  }
  ~Publisher() {
    writer_->set_listener(nullptr);
    participant_->publisher()->delete_datawriter(writer_);
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Writes one sample. Returns false if DDS refused it (e.g. a reliable
  /// writer whose history stayed full past its blocking time).
  bool publish(const T& msg) { return writer_->write(const_cast<T*>(&msg)); }

  /// Readers matched right now.
  int matched() const { return listener_.matched.load(); }
  /// Readers that have unmatched so far: deleted, or their participant's
  /// lease (1.5 s) ran out after their process died.
  std::uint64_t readers_lost() const { return listener_.lost.load(); }

  /// Waits up to `timeout` of wall time until at least `n` readers match.
  bool wait_for_subscribers(int n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  /// Waits up to `timeout` until every reliable reader acknowledged all
  /// samples written so far. Never from a DDS callback: the
  /// acknowledgements arrive on the thread that would be waiting.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(timeout.count() / 1000.0)) ==
           ReturnCode_t::RETCODE_OK;
  }

  const std::string& topic() const { return topic_; }

 private:
  struct Listener : fdds::DataWriterListener {
    void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
      matched = s.current_count;
      if (s.current_count_change < 0) lost += static_cast<std::uint64_t>(-s.current_count_change);
    }
    std::atomic<int> matched{0};
    std::atomic<std::uint64_t> lost{0};
  };
  std::shared_ptr<detail::Participant> participant_;
  std::string topic_;
  Listener listener_;
  fdds::DataWriter* writer_{nullptr};
};

/// Calls a function for every message of type T on one topic. Callbacks run
/// on a DDS thread, one at a time per subscriber: keep them short.
template <class T> class Subscriber {
 public:
  using Callback = std::function<void(const T&)>;

  Subscriber(std::shared_ptr<detail::Participant> p, const std::string& topic, const Qos& qos, Callback cb)
      : participant_(std::move(p)), topic_(topic), listener_(std::move(cb)) {
    fdds::TypeSupport type(new typename TypeSupport<T>::type());
    auto* t = participant_->topic(ros_topic(topic), type);
    auto rqos = participant_->subscriber()->get_default_datareader_qos();
    apply(qos, rqos);
    reader_ = participant_->subscriber()->create_datareader(t, rqos, &listener_);
    if (!reader_) throw DdsError("cannot create a reader on '" + topic + "' (" + qos.describe() + ")");
  }
  ~Subscriber() {
    reader_->set_listener(nullptr);
    participant_->subscriber()->delete_datareader(reader_);
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// Publishers matched right now. A publisher whose process died stops
  /// counting when its participant's lease (1.5 s) runs out.
  int matched() const { return listener_.matched.load(); }
  /// Messages received so far.
  std::uint64_t received() const { return listener_.received.load(); }

  /// Waits up to `timeout` of wall time until at least `n` publishers match.
  bool wait_for_publishers(int n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  const std::string& topic() const { return topic_; }

 private:
  struct Listener : fdds::DataReaderListener {
    explicit Listener(Callback c) : cb(std::move(c)) {}
    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        ++received;
        if (cb) cb(sample);
      }
    }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      matched = s.current_count;
    }
    Callback cb;
    T sample;  // reused: large messages keep their buffers between takes
    std::atomic<int> matched{0};
    std::atomic<std::uint64_t> received{0};
  };
  std::shared_ptr<detail::Participant> participant_;
  std::string topic_;
  Listener listener_;
  fdds::DataReader* reader_{nullptr};
};

/// Keeps the newest message of a topic, for code that polls.
template <class T> class Latest {
 public:
  Latest(std::shared_ptr<detail::Participant> p, const std::string& topic, const Qos& qos)
      : sub_(std::move(p), topic, qos, [this](const T& m) { store(m); }) {}

  /// The newest message, if any arrived.
  std::optional<T> get() const {
    std::lock_guard lock(mutex_);
    return value_;
  }
  /// Messages received so far.
  std::uint64_t count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  /// Waits up to `timeout` of wall time until `count() >= n`.
  bool wait_for(std::uint64_t n, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return count_ >= n; });
  }
  const Subscriber<T>& subscriber() const { return sub_; }

 private:
  void store(const T& m) {
    {
      std::lock_guard lock(mutex_);
      value_ = m;
      ++count_;
    }
    cv_.notify_all();
  }
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::optional<T> value_;
  std::uint64_t count_{0};
  Subscriber<T> sub_;  // last: it may call store() as soon as it exists
};

/// One DDS participant of a program.
class Node {
 public:
  /// @throws DdsError if the participant cannot be created.
  /// @throws tiago::config::ConfigError for a bad profile or domain.
  explicit Node(const std::string& name, const NodeOptions& options = {});

  template <class T> std::unique_ptr<Publisher<T>> publisher(const std::string& topic, const Qos& qos) {
    return std::make_unique<Publisher<T>>(participant_, topic, qos);
  }
  template <class T>
  std::unique_ptr<Subscriber<T>> subscribe(const std::string& topic, const Qos& qos,
                                           typename Subscriber<T>::Callback cb) {
    return std::make_unique<Subscriber<T>>(participant_, topic, qos, std::move(cb));
  }
  template <class T> std::unique_ptr<Latest<T>> latest(const std::string& topic, const Qos& qos) {
    return std::make_unique<Latest<T>>(participant_, topic, qos);
  }

  const std::string& name() const { return participant_->name(); }
  const std::string& profile() const { return participant_->profile(); }
  int domain() const { return participant_->domain(); }
  fdds::DomainParticipant* participant() const { return participant_->participant(); }
  const std::shared_ptr<detail::Participant>& shared() const { return participant_; }

 private:
  std::shared_ptr<detail::Participant> participant_;
};

}  // namespace tiago::dds
