#include "common/dds/node.hpp"

#include "common/config.hpp"
#include "common/logging.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstdlib>
#include <filesystem>
#include <set>

#ifndef TIAGO_DDS_PROFILES_DIR_DEFAULT
#define TIAGO_DDS_PROFILES_DIR_DEFAULT "deploy/dds"
#endif

namespace tiago::dds {
namespace {

constexpr int kMaxDomain = 232;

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
  participant_ = factory->create_participant(domain_, qos, options.listener, fdds::StatusMask::none());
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
