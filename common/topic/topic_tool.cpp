#include "common/topic/topic_tool.hpp"

#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"

// The generated type objects (idl/, fastddsgen -typeobject).
#include "builtin_interfacesTypeObject.h"
#include "geometry_msgsTypeObject.h"
#include "nav_msgsTypeObject.h"
#include "rosgraph_msgsTypeObject.h"
#include "sensor_msgsTypeObject.h"
#include "std_msgsTypeObject.h"
#include "tiago_actionsTypeObject.h"
#include "tiago_missionTypeObject.h"
#include "tiago_robotTypeObject.h"

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <deque>
#include <iostream>
#include <limits>
#include <numeric>
#include <set>
#include <utility>

namespace tiago::topic {
namespace {

using namespace std::chrono_literals;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using SteadyClock = std::chrono::steady_clock;

constexpr const char* kNodeName = "tiago_topic";

bool ok(ftypes::ReturnCode_t rc) { return rc == ftypes::ReturnCode_t::RETCODE_OK; }

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::max(0.0, seconds) * 1000.0));
}

/// Registers every generated type object with the TypeObjectFactory, once.
void register_project_types() {
  static std::once_flag once;
  std::call_once(once, [] {
    registerbuiltin_interfacesTypes();
    registerstd_msgsTypes();
    registergeometry_msgsTypes();
    registersensor_msgsTypes();
    registernav_msgsTypes();
    registerrosgraph_msgsTypes();
    registertiago_robotTypes();
    registertiago_actionsTypes();
    registertiago_missionTypes();
  });
}

// ---- the printer ----------------------------------------------------------

ftypes::DynamicType_ptr resolved(ftypes::DynamicType_ptr type) {
  while (type && type->get_kind() == ftypes::TK_ALIAS) type = type->get_descriptor()->get_base_type();
  return type;
}

bool is_scalar(ftypes::TypeKind kind) {
  switch (kind) {
    case ftypes::TK_BOOLEAN:
    case ftypes::TK_BYTE:
    case ftypes::TK_INT16:
    case ftypes::TK_INT32:
    case ftypes::TK_INT64:
    case ftypes::TK_UINT16:
    case ftypes::TK_UINT32:
    case ftypes::TK_UINT64:
    case ftypes::TK_FLOAT32:
    case ftypes::TK_FLOAT64:
    case ftypes::TK_FLOAT128:
    case ftypes::TK_CHAR8:
    case ftypes::TK_CHAR16:
    case ftypes::TK_STRING8:
    case ftypes::TK_STRING16:
    case ftypes::TK_ENUM:
      return true;
    default:
      return false;
  }
}

/// Shortest text that reads back as the same value, always with a point or
/// an exponent so that it reads as a float.
template <class F> std::string float_text(F v) {
  auto s = fmt::format("{}", v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";  // 'n': inf, nan
  return s;
}

/// True if YAML would read plain `s` as a number, a boolean or null.
bool reads_as_non_string(const std::string& s) {
  static const std::set<std::string> words{"true", "false", "yes", "no", "on", "off", "null", "~",
                                           ".inf", "-.inf", ".nan"};
  std::string lower(s);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (words.count(lower)) return true;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

/// A string as YAML would read it back: plain when safe, quoted otherwise.
std::string string_text(const std::string& s) {
  const bool control = std::any_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  if (control) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') q += {'\\', c};
      else if (c == '\n') q += "\\n";
      else if (c == '\t') q += "\\t";
      else if (static_cast<unsigned char>(c) < 0x20) q += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
      else q += c;
    }
    return q + "\"";
  }
  const bool plain = !s.empty() && s.find_first_of(":#,[]{}'\"&*!|>%@`") == std::string::npos && s.front() != ' ' &&
                     s.back() != ' ' && s.front() != '-' && s.front() != '?' && !reads_as_non_string(s);
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// The value of scalar member or element `id` of `d`.
std::string scalar_text(ftypes::DynamicData& d, ftypes::MemberId id, ftypes::TypeKind kind) {
  switch (kind) {
    case ftypes::TK_BOOLEAN: {
      bool v{};
      if (ok(d.get_bool_value(v, id))) return v ? "true" : "false";
      break;
    }
    case ftypes::TK_BYTE: {
      ftypes::octet v{};
      if (ok(d.get_byte_value(v, id))) return std::to_string(v);
      break;
    }
    case ftypes::TK_INT16: {
      std::int16_t v{};
      if (ok(d.get_int16_value(v, id))) return std::to_string(v);
      break;
    }
    case ftypes::TK_INT32: {
      std::int32_t v{};
      if (ok(d.get_int32_value(v, id))) return std::to_string(v);
      break;
    }
    case ftypes::TK_INT64: {
      std::int64_t v{};
      if (ok(d.get_int64_value(v, id))) return std::to_string(v);
      break;
    }
    case ftypes::TK_UINT16: {
      std::uint16_t v{};
      if (ok(d.get_uint16_value(v, id))) return std::to_string(v);
      break;
    }
    case ftypes::TK_UINT32: {
      std::uint32_t v{};
      if (ok(d.get_uint32_value(v, id))) return std::to_string(v);
      break;
    }
    case ftypes::TK_UINT64: {
      std::uint64_t v{};
      if (ok(d.get_uint64_value(v, id))) return std::to_string(v);
      break;
    }
    case ftypes::TK_FLOAT32: {
      float v{};
      if (ok(d.get_float32_value(v, id))) return float_text(v);
      break;
    }
    case ftypes::TK_FLOAT64: {
      double v{};
      if (ok(d.get_float64_value(v, id))) return float_text(v);
      break;
    }
    case ftypes::TK_FLOAT128: {
      long double v{};
      if (ok(d.get_float128_value(v, id))) return float_text(static_cast<double>(v));
      break;
    }
    case ftypes::TK_CHAR8: {
      // IDL char is ROS 2's int8 (e.g. OccupancyGrid cells): a number.
      char v{};
      if (ok(d.get_char8_value(v, id))) return std::to_string(static_cast<int>(static_cast<signed char>(v)));
      break;
    }
    case ftypes::TK_CHAR16: {
      wchar_t v{};
      if (ok(d.get_char16_value(v, id))) return std::to_string(static_cast<long>(v));
      break;
    }
    case ftypes::TK_STRING8: {
      std::string v;
      if (ok(d.get_string_value(v, id))) return string_text(v);
      break;
    }
    case ftypes::TK_STRING16: {
      std::wstring v;
      if (ok(d.get_wstring_value(v, id))) {
        std::string narrow;
        for (wchar_t c : v) narrow += c >= 0 && c < 0x80 ? static_cast<char>(c) : '?';
        return string_text(narrow);
      }
      break;
    }
    case ftypes::TK_ENUM: {
      // Not get_uint32_value: that is what makes DynamicDataHelper::print abort.
      std::string name;
      if (ok(d.get_enum_value(name, id)) && !name.empty()) return name;
      std::uint32_t v{};
      if (ok(d.get_enum_value(v, id))) return std::to_string(v);
      break;
    }
    default:
      break;
  }
  return "<unreadable>";
}

/// Walks a DynamicData along its DynamicType (DynamicData does not expose
/// its type), writing YAML-like lines.
class Printer {
 public:
  explicit Printer(std::size_t max_items) : max_items_(max_items) {}

  /// The members of a struct, one `key: value` per line at `indent`.
  void members(ftypes::DynamicData& d, const ftypes::DynamicType_ptr& type, int indent, std::string& out) const {
    std::map<ftypes::MemberId, ftypes::DynamicTypeMember*> all;
    type->get_all_members(all);
    for (const auto& [id, member] : all) {
      out += pad(indent) + member->get_name() + ":";
      value(d, id, resolved(member->get_descriptor()->get_type()), indent, out);
    }
  }

 private:
  static std::string pad(int indent) { return std::string(static_cast<std::size_t>(indent), ' '); }

  /// Member or element `id` of `parent`, written after its "key:" or "-".
  void value(ftypes::DynamicData& parent, ftypes::MemberId id, const ftypes::DynamicType_ptr& type, int indent,
             std::string& out) const {
    if (!type) {
      out += " <unknown type>\n";
      return;
    }
    const auto kind = type->get_kind();
    if (is_scalar(kind)) {
      out += " " + scalar_text(parent, id, kind) + "\n";
      return;
    }
    ftypes::DynamicData* child = parent.loan_value(id);
    if (!child) {
      out += " <unreadable>\n";
      return;
    }
    switch (kind) {
      case ftypes::TK_STRUCTURE:
        if (type->get_members_count() == 0) {
          out += " {}\n";
        } else {
          out += "\n";
          members(*child, type, indent + 2, out);
        }
        break;
      case ftypes::TK_SEQUENCE:
      case ftypes::TK_ARRAY:
        collection(*child, type, indent, out);
        break;
      case ftypes::TK_BITMASK: {
        std::uint64_t bits{};
        out += ok(child->get_bitmask_value(bits)) ? fmt::format(" 0x{:x}\n", bits) : std::string(" <unreadable>\n");
        break;
      }
      default:
        out += fmt::format(" <{} not shown>\n", kind == ftypes::TK_UNION ? "union" : kind == ftypes::TK_MAP ? "map" : "value");
        break;
    }
    parent.return_loaned_value(child);
  }

  /// A sequence or an array: flow style for scalars (summarised beyond
  /// max_items_), a block list of items otherwise. Arrays of several
  /// dimensions are shown flat, row-major.
  void collection(ftypes::DynamicData& c, const ftypes::DynamicType_ptr& type, int indent, std::string& out) const {
    const auto element = resolved(type->get_descriptor()->get_element_type());
    const std::size_t n = type->get_kind() == ftypes::TK_ARRAY ? type->get_total_bounds() : c.get_item_count();
    if (n == 0 || !element) {
      out += " []\n";
      return;
    }
    const std::size_t shown = std::min(n, max_items_);
    if (is_scalar(element->get_kind())) {
      std::string items;
      for (std::size_t i = 0; i < shown; ++i) {
        if (i) items += ", ";
        items += scalar_text(c, static_cast<ftypes::MemberId>(i), element->get_kind());
      }
      if (n <= max_items_) out += " [" + items + "]\n";
      else out += fmt::format(" [{} items] {}{}...\n", n, items, shown ? ", " : "");
      return;
    }
    out += n > max_items_ ? fmt::format("  # {} items, the first {} shown\n", n, shown) : std::string("\n");
    for (std::size_t i = 0; i < shown; ++i) {
      const auto id = static_cast<ftypes::MemberId>(i);
      std::string item;
      if (element->get_kind() == ftypes::TK_STRUCTURE && element->get_members_count() > 0) {
        ftypes::DynamicData* e = c.loan_value(id);
        if (e) {
          members(*e, element, indent + 4, item);
          c.return_loaned_value(e);
          const auto dash = static_cast<std::size_t>(indent) + 2;
          if (item.size() > dash) item[dash] = '-';  // "    key:" -> "  - key:"
        } else {
          item = pad(indent + 2) + "- <unreadable>\n";
        }
      } else {
        item = pad(indent + 2) + "-";
        value(c, id, element, indent + 2, item);
      }
      out += item;
    }
  }

  std::size_t max_items_;
};

// ---- subscriptions made at run time -----------------------------------------

/// Takes samples of any type without decoding them: hz only counts.
class CountingType : public fdds::TopicDataType {
 public:
  explicit CountingType(const std::string& dds_type) {
    setName(dds_type.c_str());
    m_typeSize = 4096;  // initial payload buffers; larger samples grow them
    m_isGetKeyDefined = false;
    // Match by type name only, as for the DynamicPubSubType of echo.
    auto_fill_type_information(false);
    auto_fill_type_object(false);
  }
  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t*) override { return false; }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    *static_cast<std::uint32_t*>(data) = payload->length;
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return std::uint32_t{0}; };
  }
  void* createData() override { return new std::uint32_t(0); }
  void deleteData(void* data) override { delete static_cast<std::uint32_t*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

/// The DynamicPubSubType of echo, warning once when samples are large:
/// Fast DDS 2.9 decodes every element of a sequence into a DynamicData of
/// its own (a 640x480 RGB image took 53 s and 400 MB).
class EchoPubSubType : public ftypes::DynamicPubSubType {
 public:
  static constexpr std::uint32_t kSlowPayload = 256 * 1024;

  EchoPubSubType(ftypes::DynamicType_ptr type, const std::string& dds_type) : DynamicPubSubType(std::move(type)) {
    // Registered under the name on the wire, matched by name only: type
    // information made from the DynamicType differs from the generated one
    // and the writer would never match.
    setName(dds_type.c_str());
    auto_fill_type_information(false);
    auto_fill_type_object(false);
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length > kSlowPayload && !warned_.exchange(true))
      log::warn("samples of {} are {} KiB: Fast DDS 2.9 dynamic types decode them slowly (about a minute and 400 MB "
                "for a 640x480 RGB image)",
                getName(), payload->length / 1024);
    return DynamicPubSubType::deserialize(payload, data);
  }

 private:
  std::atomic<bool> warned_{false};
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
    // Request no liveliness lease: writers offering any lease match.
    rqos.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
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

/// Warns once when a publisher's QoS keeps it from matching.
class WarningListener : public fdds::DataReaderListener {
 public:
  void on_requested_incompatible_qos(fdds::DataReader* reader, const fdds::RequestedIncompatibleQosStatus& s) override {
    if (!warned_.exchange(true))
      log::warn("a publisher of '{}' offers QoS incompatible with this reader (policy {}); it is not shown",
                user_topic(reader->get_topicdescription()->get_name()), s.last_policy_id);
  }

 private:
  std::atomic<bool> warned_{false};
};

/// Decodes and formats samples on the DDS thread; echo() prints them.
class EchoListener : public WarningListener {
 public:
  EchoListener(ftypes::DynamicType_ptr type, std::size_t max_items) : type_(std::move(type)), printer_(max_items) {}

  void on_data_available(fdds::DataReader* reader) override {
    auto* factory = ftypes::DynamicDataFactory::get_instance();
    for (;;) {
      // A fresh DynamicData per sample: nothing of the previous one stays.
      ftypes::DynamicData* data = factory->create_data(type_);
      fdds::SampleInfo info;
      const bool took = ok(reader->take_next_sample(data, &info));
      std::string text;
      if (took && info.valid_data) printer_.members(*data, type_, 0, text);
      factory->delete_data(data);
      if (!took) break;
      if (!info.valid_data) continue;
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
  ftypes::DynamicType_ptr type_;
  Printer printer_;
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

/// The writers of `dds_topic`, waiting up to `wait_s`.
/// @throws TopicError if none appears (and no stop was requested).
std::vector<Endpoint> find_writers(const Discovery& discovery, const std::string& dds_topic, double wait_s) {
  auto writers = discovery.wait_for_writers(dds_topic, to_ms(wait_s));
  if (writers.empty() && !shutdown::requested())
    throw TopicError(fmt::format("no publisher of '{}' within {} s (`tiago_topic list` shows the topics; is "
                                 "TIAGO_DOMAIN_ID the stack's?)",
                                 user_topic(dds_topic), wait_s));
  for (const auto& w : writers)
    if (w.type != writers.front().type)
      log::warn("publishers of '{}' disagree on the type ({} and {}); using {}", user_topic(dds_topic),
                writers.front().type, w.type, writers.front().type);
  return writers;
}

}  // namespace

// ---- names and types ------------------------------------------------------

std::string user_topic(const std::string& dds_topic) {
  return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(3) : dds_topic;
}

std::string type_object_name(const std::string& dds_type) {
  const std::string marker = "::dds_::";
  const auto at = dds_type.rfind(marker);
  if (at == std::string::npos || dds_type.size() <= at + marker.size() + 1 || dds_type.back() != '_') return dds_type;
  return dds_type.substr(0, at) + "::" + dds_type.substr(at + marker.size(), dds_type.size() - at - marker.size() - 1);
}

ftypes::DynamicType_ptr project_type(const std::string& dds_type) {
  register_project_types();
  const auto name = type_object_name(dds_type);
  auto* factory = ftypes::TypeObjectFactory::get_instance();
  // The complete type objects: the minimal ones carry no member names.
  const auto* identifier = factory->get_type_identifier(name, true);
  const auto* object = factory->get_type_object(name, true);
  if (!identifier || !object) return {};
  return factory->build_dynamic_type(name, identifier, object);
}

std::string format_sample(ftypes::DynamicData& data, const ftypes::DynamicType_ptr& type, std::size_t max_items) {
  std::string out;
  if (type && type->get_kind() == ftypes::TK_STRUCTURE) Printer(max_items).members(data, type, 0, out);
  else out = "<not a struct>\n";
  return out;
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

// ---- discovery ------------------------------------------------------------

void Discovery::on_publisher_discovery(fdds::DomainParticipant*, WriterDiscoveryInfo&& info) {
  if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) return update(info.info.guid(), std::nullopt);
  Endpoint e;
  e.topic = info.info.topicName().to_string();
  e.type = info.info.typeName().to_string();
  e.writer = true;
  e.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = info.info.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  e.participant = info.info.guid().guidPrefix;
  update(info.info.guid(), std::move(e));
}

void Discovery::on_subscriber_discovery(fdds::DomainParticipant*, ReaderDiscoveryInfo&& info) {
  if (info.status == ReaderDiscoveryInfo::REMOVED_READER) return update(info.info.guid(), std::nullopt);
  Endpoint e;
  e.topic = info.info.topicName().to_string();
  e.type = info.info.typeName().to_string();
  e.writer = false;
  e.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = info.info.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  e.participant = info.info.guid().guidPrefix;
  update(info.info.guid(), std::move(e));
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

std::vector<Endpoint> Discovery::writers(const std::string& dds_topic) const {
  std::lock_guard lock(mutex_);
  std::vector<Endpoint> out;
  for (const auto& [guid, e] : endpoints_)
    if (e.writer && e.topic == dds_topic && !ignored(e)) out.push_back(e);
  return out;
}

std::vector<Endpoint> Discovery::wait_for_writers(const std::string& dds_topic,
                                                  std::chrono::milliseconds timeout) const {
  const auto end = SteadyClock::now() + timeout;
  for (;;) {
    if (auto w = writers(dds_topic); !w.empty()) return w;
    const auto now = SteadyClock::now();
    if (now >= end || shutdown::requested()) return {};
    // Short slices: a stop request is seen promptly.
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::min<SteadyClock::duration>(end - now, 50ms));
  }
}

// ---- the subcommands ------------------------------------------------------

int list(const ListOptions& options, std::ostream& out) {
  Discovery discovery;
  dds::Node node(kNodeName, node_options(discovery));
  discovery.ignore(node.participant()->guid().guidPrefix);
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
  register_project_types();
  Discovery discovery;
  dds::Node node(kNodeName, node_options(discovery));
  discovery.ignore(node.participant()->guid().guidPrefix);
  const auto topic = dds::ros_topic(options.topic);
  const auto writers = find_writers(discovery, topic, options.wait_s);
  if (writers.empty()) return 0;  // stopped while waiting
  const auto& dds_type = writers.front().type;
  auto type = project_type(dds_type);
  if (!type)
    throw TopicError(fmt::format("'{}' has type {}, which is not one of the project's types (idl/*.idl): tiago_topic "
                                 "cannot decode it",
                                 user_topic(topic), dds_type));
  EchoListener listener(type, options.max_items);
  Reader reader(node, topic, fdds::TypeSupport(new EchoPubSubType(type, dds_type)), reader_qos(writers), &listener);
  for (int printed = 0; !shutdown::requested() && (options.count == 0 || printed < options.count);) {
    if (auto text = listener.next(100ms)) {
      out << *text << "---\n" << std::flush;
      ++printed;
    }
  }
  return 0;
}

int hz(const HzOptions& options, std::ostream& out) {
  Discovery discovery;
  dds::Node node(kNodeName, node_options(discovery));
  discovery.ignore(node.participant()->guid().guidPrefix);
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

int run(int argc, char** argv) {
  CLI::App app{
      "Lists, prints and times the DDS topics of the stack, like `ros2 topic`. Domain from TIAGO_DOMAIN_ID, transport "
      "from TIAGO_DDS_PROFILE (default shm). Topic names are given and shown without ROS 2's \"rt/\" prefix (given "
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

  tiago::parse_cli(app, argc, argv);
  if (once) echo_options.count = 1;
  return tiago::run_main("tiago_topic", [&] {
    try {
      if (*list_cmd) return list(list_options, std::cout);
      if (*echo_cmd) return echo(echo_options, std::cout);
      if (*hz_cmd) return hz(hz_options, std::cout);
      return kExitUsage;
    } catch (const TopicError& e) {
      log::error("{}", e.what());
      return kExitFailure;
    }
  });
}

}  // namespace tiago::topic
