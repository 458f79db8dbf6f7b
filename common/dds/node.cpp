#include "common/dds/node.hpp"

#include "common/config.hpp"
#include "common/logging.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <cstdlib>
#include <filesystem>
#include <set>

#ifndef TIAGO_DDS_PROFILES_DIR_DEFAULT
#define TIAGO_DDS_PROFILES_DIR_DEFAULT "deploy/dds"
#endif

namespace tiago::dds {
namespace {

constexpr int kMaxDomain = 232;

// RTPS's well-known ports (RTPS 2.3, 9.6.1.1): a participant's two
// unicast ports are kPortBase + kDomainGain * domain + 10 + 2 * id (+ 1).
constexpr int kPortBase = 7400;
constexpr int kDomainGain = 250;
constexpr int kMaxParticipantId = 119;  // the last whose ports stay within its domain's 250

bool uses_shared_memory(const fdds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) return true;  // UDP and shared memory
  for (const auto& t : qos.transport().user_transports)
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) return true;
  return false;
}

/// Whether /dev/shm holds a port of participant `id` on `domain`: a live
/// participant's, or one a killed process left behind.
bool shm_ports_exist(int domain, int id) {
  const int first = kPortBase + kDomainGain * domain + 10 + 2 * id;
  for (const int port : {first, first + 1})
    if (std::filesystem::exists("/dev/shm/fastrtps_port" + std::to_string(port))) return true;
  return false;
}

/// Creates the participant. Over shared memory, with an id whose ports no
/// other process holds or left behind: Fast DDS 2.9 (left to choose) takes
/// the lowest id whose ports are unlocked, which includes those of a
/// process killed with SIGKILL; it then deletes and re-creates such a port,
/// while the live participants go on writing into the deleted one, so that
/// nothing reaches the new participant (seen after a restart in a kill run:
/// the simulator and the tree mapped `fastrtps_port30421 (deleted)`;
/// eProsima/Fast-DDS#4728). The ports of a participant that ended normally
/// are gone, so ids are reused then.
fdds::DomainParticipant* create_participant(int domain, fdds::DomainParticipantQos qos,
                                            fdds::DomainParticipantListener* listener) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!uses_shared_memory(qos) || qos.wire_protocol().participant_id >= 0)
    return factory->create_participant(domain, qos, listener, fdds::StatusMask::none());
  for (int id = 0; id <= kMaxParticipantId; ++id) {
    if (shm_ports_exist(domain, id)) continue;
    qos.wire_protocol().participant_id = id;
    if (auto* p = factory->create_participant(domain, qos, listener, fdds::StatusMask::none())) return p;
  }
  return nullptr;
}

/// Loads each XML file once per process; Fast DDS keeps the profiles.
void load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard lock(mutex);
  if (loaded.count(file)) return;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK)
    throw config::ConfigError(file, "", "Fast DDS could not load this XML profile file");
  loaded.insert(file);
}

}  // namespace

int domain_from_env() {
  const char* text = std::getenv("TIAGO_DOMAIN_ID");
  if (!text || !*text) return 0;
  char* end = nullptr;
  long v = std::strtol(text, &end, 10);
  if (*end != '\0' || v < 0 || v > kMaxDomain)
    throw config::ConfigError("environment", "TIAGO_DOMAIN_ID",
                              fmt::format("expected an integer in [0, {}], got '{}'", kMaxDomain, text));
  return static_cast<int>(v);
}

std::string profile_file(const std::string& profile) {
  namespace fs = std::filesystem;
  if (profile.size() > 4 && profile.substr(profile.size() - 4) == ".xml") {
    if (!fs::exists(profile)) throw config::ConfigError(profile, "", "no such DDS profile file");
    return profile;
  }
  const char* dir_env = std::getenv("TIAGO_DDS_PROFILES_DIR");
  fs::path dir = dir_env && *dir_env ? fs::path(dir_env) : fs::path(TIAGO_DDS_PROFILES_DIR_DEFAULT);
  fs::path file = dir / (profile + ".xml");
  if (!fs::exists(file))
    throw config::ConfigError(file.string(), "profile",
                              fmt::format("no DDS transport profile '{}' (expected shm, udp, discovery_client or "
                                          "a path to an .xml file; set TIAGO_DDS_PROFILES_DIR to look elsewhere)",
                                          profile));
  return file.string();
}

std::string ros_topic(const std::string& name) { return name.rfind("rt/", 0) == 0 ? name : "rt/" + name; }

namespace detail {

Participant::Participant(const std::string& name, const NodeOptions& options) : name_(name) {
  profile_ = options.profile;
  if (profile_.empty()) {
    const char* env = std::getenv("TIAGO_DDS_PROFILE");
    profile_ = env && *env ? env : "shm";
  }
  domain_ = options.domain ? *options.domain : domain_from_env();
  if (domain_ < 0 || domain_ > kMaxDomain)
    throw config::ConfigError("NodeOptions", "domain", fmt::format("expected 0..{}, got {}", kMaxDomain, domain_));

  const auto file = profile_file(profile_);
  load_profiles_once(file);
  // Each file names its participant profile after itself, so that one
  // process may load several files.
  const auto participant_profile = "tiago_" + std::filesystem::path(file).stem().string();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Start from the XML's participant QoS and change only the name.
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) != ReturnCode_t::RETCODE_OK)
    throw config::ConfigError(file, participant_profile, "the file has no participant profile of this name");
  qos.name(name);
  participant_ = create_participant(domain_, qos, options.listener);
  if (!participant_) throw DdsError(fmt::format("cannot create participant '{}' on domain {} with {}", name, domain_, file));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create DDS publisher/subscriber for '" + name + "'");
  }
  log::debug("dds: participant '{}' on domain {} with profile {}", name, domain_, profile_);
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw DdsError(fmt::format("topic '{}' has type {}, not {}", name, it->second->get_type_name(), type.get_type_name()));
    return it->second;
  }
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot register type " + type.get_type_name());
  auto* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw DdsError("cannot create topic " + name);
  topics_[name] = topic;
  return topic;
}

}  // namespace detail

Node::Node(const std::string& name, const NodeOptions& options)
    : participant_(std::make_shared<detail::Participant>(name, options)) {}

}  // namespace tiago::dds
