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
#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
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

// ---- the text of values ---------------------------------------------------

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

// ---- the decoder ------------------------------------------------------------
//
// Samples are kept as the bytes that came (RawType) and walked along a
// Layout compiled once from the DynamicType. DynamicData would make an
// object per sequence element (53 s and 400 MB for a 640x480 RGB image);
// this reads the few values it prints and steps over the rest of a
// sequence of primitives by arithmetic.

/// The bytes on the wire of a primitive kind (also its alignment, at most
/// 8); 0 for the others. Fast CDR 1 writes wchar as 4 bytes.
std::size_t wire_size(ftypes::TypeKind kind) {
  switch (kind) {
    case ftypes::TK_BOOLEAN:
    case ftypes::TK_BYTE:
    case ftypes::TK_CHAR8:
      return 1;
    case ftypes::TK_INT16:
    case ftypes::TK_UINT16:
      return 2;
    case ftypes::TK_INT32:
    case ftypes::TK_UINT32:
    case ftypes::TK_FLOAT32:
    case ftypes::TK_CHAR16:
    case ftypes::TK_ENUM:
      return 4;
    case ftypes::TK_INT64:
    case ftypes::TK_UINT64:
    case ftypes::TK_FLOAT64:
      return 8;
    case ftypes::TK_FLOAT128:
      return 16;
    default:
      return 0;
  }
}

/// What decoding needs of a type, taken once from its DynamicType.
struct Layout {
  struct Member {
    std::string name;
    const Layout* type{nullptr};
  };
  ftypes::TypeKind kind{ftypes::TK_NONE};  ///< never TK_ALIAS; TK_NONE: no type known
  std::size_t size{0};  ///< of a value of fixed size (primitive, enum, bitmask) on the wire; else 0
  bool empty{false};    ///< nothing on the wire: a struct without members, an array of those
  std::vector<Member> members;  ///< TK_STRUCTURE; TK_UNION: its cases
  const Layout* element{nullptr};  ///< TK_SEQUENCE, TK_ARRAY; TK_MAP: the value
  const Layout* key{nullptr};      ///< TK_MAP
  const Layout* discriminator{nullptr};  ///< TK_UNION
  std::vector<std::vector<std::uint64_t>> labels;  ///< TK_UNION: of each case
  std::optional<std::size_t> default_case;  ///< TK_UNION
  std::size_t length{0};  ///< TK_ARRAY: the elements of all dimensions
  std::map<std::uint32_t, std::string> enumerators;  ///< TK_ENUM: names by value
};

/// The Layouts of a type and of the types it uses; references stay valid.
class LayoutSet {
 public:
  explicit LayoutSet(const ftypes::DynamicType_ptr& type) : root_(compile(type, 0)) {}
  const Layout& root() const { return *root_; }

 private:
  static constexpr int kMaxDepth = 64;  // a type nested deeper is taken as broken

  const Layout* compile(ftypes::DynamicType_ptr type, int depth) {
    type = resolved(std::move(type));
    Layout& l = all_.emplace_back();  // a deque: `l` survives the recursion
    if (!type || depth > kMaxDepth) return &l;
    const auto* d = type->get_descriptor();
    l.kind = type->get_kind();
    l.size = wire_size(l.kind);
    switch (l.kind) {
      case ftypes::TK_ENUM: {
        std::map<ftypes::MemberId, ftypes::DynamicTypeMember*> all;
        type->get_all_members(all);  // enumerators by value
        for (const auto& [id, member] : all) l.enumerators[id] = member->get_name();
        break;
      }
      case ftypes::TK_BITMASK: {
        const auto bits = d->get_bounds(0);
        l.size = bits <= 8 ? 1 : bits <= 16 ? 2 : bits <= 32 ? 4 : 8;
        break;
      }
      case ftypes::TK_STRUCTURE: {
        std::map<ftypes::MemberId, ftypes::DynamicTypeMember*> all;
        type->get_all_members(all);
        l.empty = true;
        for (const auto& [id, member] : all) {
          l.members.push_back({member->get_name(), compile(member->get_descriptor()->get_type(), depth + 1)});
          l.empty = l.empty && l.members.back().type->empty;
        }
        break;
      }
      case ftypes::TK_SEQUENCE:
        l.element = compile(d->get_element_type(), depth + 1);
        break;
      case ftypes::TK_ARRAY:
        l.element = compile(d->get_element_type(), depth + 1);
        l.length = type->get_total_bounds();
        l.empty = l.length == 0 || l.element->empty;
        break;
      case ftypes::TK_MAP:
        l.key = compile(d->get_key_element_type(), depth + 1);
        l.element = compile(d->get_element_type(), depth + 1);
        break;
      case ftypes::TK_UNION: {
        l.discriminator = compile(d->get_discriminator_type(), depth + 1);
        std::map<ftypes::MemberId, ftypes::DynamicTypeMember*> all;
        type->get_all_members(all);
        for (const auto& [id, member] : all) {
          if (member->is_default_union_value()) l.default_case = l.members.size();
          l.labels.push_back(member->get_union_labels());
          l.members.push_back({member->get_name(), compile(member->get_descriptor()->get_type(), depth + 1)});
        }
        break;
      }
      default:
        break;
    }
    return &l;
  }

  std::deque<Layout> all_;
  const Layout* root_;
};

/// Reads classic CDR (XCDR1) as Fast DDS 2.9 writes it: after the 4-byte
/// encapsulation header, each primitive aligned to its size (at most 8)
/// from the end of the header.
class CdrReader {
 public:
  /// @throws TopicError if the header is not that of plain CDR.
  CdrReader(const std::uint8_t* data, std::size_t size) {
    if (size < 4) throw TopicError(fmt::format("a sample of {} bytes has no CDR header", size));
    // Representation identifiers CDR_BE (0x0000) and CDR_LE (0x0001).
    if (data[0] != 0 || data[1] > 1)
      throw TopicError(fmt::format("the sample is encoded as 0x{:02x}{:02x}, not plain CDR (XCDR1)", data[0], data[1]));
    swap_ = (data[1] == 1) != (std::endian::native == std::endian::little);
    data_ = data + 4;
    size_ = size - 4;
  }

  /// Moves to the next multiple of `n` (1, 2, 4 or 8).
  void align(std::size_t n) { pos_ = (pos_ + n - 1) & ~(n - 1); }

  /// Steps over `n` bytes.
  void skip(std::size_t n) {
    need(n);
    pos_ += n;
  }

  /// `n` bytes, in place.
  const char* bytes(std::size_t n) {
    need(n);
    const auto* p = reinterpret_cast<const char*>(data_ + pos_);
    pos_ += n;
    return p;
  }

  /// A primitive, aligned.
  template <class T> T read() {
    align(std::min<std::size_t>(sizeof(T), 8));
    need(sizeof(T));
    std::array<std::uint8_t, sizeof(T)> raw;
    std::memcpy(raw.data(), data_ + pos_, sizeof(T));
    if (swap_) std::reverse(raw.begin(), raw.end());
    pos_ += sizeof(T);
    T v;
    std::memcpy(&v, raw.data(), sizeof(T));
    return v;
  }

 private:
  void need(std::size_t n) const {
    if (pos_ > size_ || n > size_ - pos_)
      throw TopicError(fmt::format("the sample ends at byte {}, before its type does", size_ + 4));
  }

  const std::uint8_t* data_{nullptr};
  std::size_t size_{0};
  std::size_t pos_{0};  ///< from the end of the header
  bool swap_{false};
};

/// Walks a sample along its Layout, writing YAML-like lines.
class Decoder {
 public:
  Decoder(CdrReader& in, std::size_t max_items) : in_(in), max_items_(max_items) {}

  /// The members of a struct, one `key: value` per line at `indent`.
  void members(const Layout& s, int indent, std::string& out) {
    for (const auto& m : s.members) {
      out += pad(indent) + m.name + ":";
      value(*m.type, indent, out);
    }
  }

 private:
  static std::string pad(int indent) { return std::string(static_cast<std::size_t>(indent), ' '); }

  [[noreturn]] static void cannot_decode(const Layout& t) {
    if (t.kind == ftypes::TK_NONE) throw TopicError("a member's type is not described by the type objects");
    throw TopicError(fmt::format("members of type kind 0x{:02x} cannot be decoded", t.kind));
  }

  /// A member or an element, written after its "key:" or "-".
  void value(const Layout& t, int indent, std::string& out) {
    if (is_scalar(t.kind)) {
      out += " " + scalar(t) + "\n";
      return;
    }
    switch (t.kind) {
      case ftypes::TK_STRUCTURE:
        if (t.members.empty()) {
          out += " {}\n";
        } else {
          out += "\n";
          members(t, indent + 2, out);
        }
        break;
      case ftypes::TK_SEQUENCE:
      case ftypes::TK_ARRAY:
        collection(t, indent, out);
        break;
      case ftypes::TK_BITMASK:
        out += fmt::format(" 0x{:x}\n", unsigned_value(t.size));
        break;
      case ftypes::TK_UNION:
      case ftypes::TK_MAP:
        skip(t);
        out += t.kind == ftypes::TK_UNION ? " <union not shown>\n" : " <map not shown>\n";
        break;
      default:
        cannot_decode(t);
    }
  }

  /// A sequence or an array: flow style for scalars (summarised beyond
  /// max_items_), a block list of items otherwise. Arrays of several
  /// dimensions are shown flat, row-major. Only the items shown are
  /// decoded.
  void collection(const Layout& t, int indent, std::string& out) {
    const std::size_t n = t.kind == ftypes::TK_ARRAY ? t.length : in_.read<std::uint32_t>();
    if (n == 0) {
      out += " []\n";
      return;
    }
    const Layout& element = *t.element;
    const std::size_t shown = std::min(n, max_items_);
    if (is_scalar(element.kind)) {
      std::string items;
      for (std::size_t i = 0; i < shown; ++i) {
        if (i) items += ", ";
        items += scalar(element);
      }
      skip(element, n - shown);
      if (n <= max_items_) out += " [" + items + "]\n";
      else out += fmt::format(" [{} items] {}{}...\n", n, items, shown ? ", " : "");
      return;
    }
    out += n > max_items_ ? fmt::format("  # {} items, the first {} shown\n", n, shown) : std::string("\n");
    for (std::size_t i = 0; i < shown; ++i) {
      std::string item;
      if (element.kind == ftypes::TK_STRUCTURE && !element.members.empty()) {
        members(element, indent + 4, item);
        const auto dash = static_cast<std::size_t>(indent) + 2;
        if (item.size() > dash) item[dash] = '-';  // "    key:" -> "  - key:"
      } else {
        item = pad(indent + 2) + "-";
        value(element, indent + 2, item);
      }
      out += item;
    }
    skip(element, n - shown);
  }

  /// The text of a value of a scalar kind (is_scalar).
  std::string scalar(const Layout& t) {
    switch (t.kind) {
      case ftypes::TK_BOOLEAN:
        return in_.read<std::uint8_t>() ? "true" : "false";
      case ftypes::TK_BYTE:
        return std::to_string(in_.read<std::uint8_t>());
      case ftypes::TK_INT16:
        return std::to_string(in_.read<std::int16_t>());
      case ftypes::TK_INT32:
        return std::to_string(in_.read<std::int32_t>());
      case ftypes::TK_INT64:
        return std::to_string(in_.read<std::int64_t>());
      case ftypes::TK_UINT16:
        return std::to_string(in_.read<std::uint16_t>());
      case ftypes::TK_UINT32:
        return std::to_string(in_.read<std::uint32_t>());
      case ftypes::TK_UINT64:
        return std::to_string(in_.read<std::uint64_t>());
      case ftypes::TK_FLOAT32:
        return float_text(in_.read<float>());
      case ftypes::TK_FLOAT64:
        return float_text(in_.read<double>());
      case ftypes::TK_FLOAT128:
        static_assert(sizeof(long double) == 16, "Fast CDR writes long double as 16 bytes");
        return float_text(static_cast<double>(in_.read<long double>()));
      case ftypes::TK_CHAR8:
        // IDL char is ROS 2's int8 (e.g. OccupancyGrid cells): a number.
        return std::to_string(static_cast<int>(in_.read<std::int8_t>()));
      case ftypes::TK_CHAR16:
        return std::to_string(static_cast<long>(static_cast<wchar_t>(in_.read<std::uint32_t>())));
      case ftypes::TK_STRING8: {
        // The length counts the terminating NUL (0 for "" from some writers).
        const auto n = in_.read<std::uint32_t>();
        const char* s = in_.bytes(n);
        return string_text(std::string(s, n && s[n - 1] == '\0' ? n - 1 : n));
      }
      case ftypes::TK_STRING16: {
        // Fast CDR 1: the length without a NUL, then 4 bytes per character.
        const auto n = in_.read<std::uint32_t>();
        std::string narrow;
        for (std::uint32_t i = 0; i < n; ++i) {
          const auto c = static_cast<wchar_t>(in_.read<std::uint32_t>());
          narrow += c >= 0 && c < 0x80 ? static_cast<char>(c) : '?';
        }
        return string_text(narrow);
      }
      case ftypes::TK_ENUM: {
        const auto v = in_.read<std::uint32_t>();
        const auto it = t.enumerators.find(v);
        return it != t.enumerators.end() && !it->second.empty() ? it->second : std::to_string(v);
      }
      default:
        cannot_decode(t);
    }
  }

  /// An unsigned integer of `size` bytes.
  std::uint64_t unsigned_value(std::size_t size) {
    switch (size) {
      case 1:
        return in_.read<std::uint8_t>();
      case 2:
        return in_.read<std::uint16_t>();
      case 4:
        return in_.read<std::uint32_t>();
      default:
        return in_.read<std::uint64_t>();
    }
  }

  /// The discriminator of a union as its labels hold it (signed values
  /// sign-extended).
  std::uint64_t label(const Layout& d) {
    switch (d.kind) {
      case ftypes::TK_CHAR8:
        return static_cast<std::uint64_t>(std::int64_t{in_.read<std::int8_t>()});
      case ftypes::TK_INT16:
        return static_cast<std::uint64_t>(std::int64_t{in_.read<std::int16_t>()});
      case ftypes::TK_INT32:
        return static_cast<std::uint64_t>(std::int64_t{in_.read<std::int32_t>()});
      case ftypes::TK_INT64:
        return static_cast<std::uint64_t>(in_.read<std::int64_t>());
      case ftypes::TK_BOOLEAN:
      case ftypes::TK_BYTE:
      case ftypes::TK_UINT16:
      case ftypes::TK_UINT32:
      case ftypes::TK_UINT64:
      case ftypes::TK_CHAR16:
      case ftypes::TK_ENUM:
        return unsigned_value(d.size);
      default:
        cannot_decode(d);
    }
  }

  /// Steps over `count` values of type `t`: by arithmetic when they have a
  /// fixed size, else one by one.
  void skip(const Layout& t, std::size_t count) {
    if (count == 0 || t.empty) return;
    if (t.size) {
      in_.align(std::min<std::size_t>(t.size, 8));
      in_.skip(count * t.size);  // count < 2^32, size <= 16: no overflow
      return;
    }
    for (std::size_t i = 0; i < count; ++i) skip(t);
  }

  /// Steps over one value of type `t`.
  void skip(const Layout& t) {
    if (t.size) return skip(t, 1);
    switch (t.kind) {
      case ftypes::TK_STRING8:
        in_.skip(in_.read<std::uint32_t>());
        break;
      case ftypes::TK_STRING16:
        in_.skip(std::size_t{in_.read<std::uint32_t>()} * 4);
        break;
      case ftypes::TK_STRUCTURE:
        for (const auto& m : t.members) skip(*m.type);
        break;
      case ftypes::TK_SEQUENCE:
        skip(*t.element, in_.read<std::uint32_t>());
        break;
      case ftypes::TK_ARRAY:
        skip(*t.element, t.length);
        break;
      case ftypes::TK_MAP:
        for (std::uint32_t i = 0, n = in_.read<std::uint32_t>(); i < n; ++i) {
          skip(*t.key);
          skip(*t.element);
        }
        break;
      case ftypes::TK_UNION: {
        const auto d = label(*t.discriminator);
        std::optional<std::size_t> selected;
        for (std::size_t i = 0; i < t.labels.size() && !selected; ++i)
          if (std::find(t.labels[i].begin(), t.labels[i].end(), d) != t.labels[i].end()) selected = i;
        if (!selected) selected = t.default_case;
        if (selected) skip(*t.members[*selected].type);
        break;
      }
      default:
        cannot_decode(t);
    }
  }

  CdrReader& in_;
  std::size_t max_items_;
};

// ---- subscriptions made at run time -----------------------------------------

/// A type support for any type, registered under the name on the wire and
/// matched by name only: samples are not decoded by Fast DDS. (Type
/// information made from a DynamicType differs from the generated one, and
/// a writer sending it would never match.)
class UndecodedType : public fdds::TopicDataType {
 public:
  explicit UndecodedType(const std::string& dds_type) {
    setName(dds_type.c_str());
    m_typeSize = 4096;  // initial payload buffers; larger samples grow them
    m_isGetKeyDefined = false;
    auto_fill_type_information(false);
    auto_fill_type_object(false);
  }
  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return std::uint32_t{0}; };
  }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

/// Takes samples of any type as their size only: hz counts them.
class CountingType : public UndecodedType {
 public:
  using UndecodedType::UndecodedType;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    *static_cast<std::uint32_t*>(data) = payload->length;
    return true;
  }
  void* createData() override { return new std::uint32_t(0); }
  void deleteData(void* data) override { delete static_cast<std::uint32_t*>(data); }
};

/// Takes samples of any type as their serialized bytes (encapsulation
/// header included), into a std::vector<std::uint8_t>: echo decodes them
/// with a SampleFormatter.
class RawType : public UndecodedType {
 public:
  using UndecodedType::UndecodedType;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    static_cast<std::vector<std::uint8_t>*>(data)->assign(payload->data, payload->data + payload->length);
    return true;
  }
  void* createData() override { return new std::vector<std::uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }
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
  EchoListener(SampleFormatter formatter, std::size_t max_items)
      : formatter_(std::move(formatter)), max_items_(max_items) {}

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (ok(reader->take_next_sample(&bytes_, &info))) {
      if (!info.valid_data) continue;
      std::string text;
      try {
        text = formatter_.format(bytes_.data(), bytes_.size(), max_items_);
      } catch (const TopicError& e) {
        if (failures_++ == 0)
          log::warn("a sample on '{}' cannot be decoded ({}); it is not shown (later ones: at debug level)",
                    user_topic(reader->get_topicdescription()->get_name()), e.what());
        else
          log::debug("sample not decoded ({}), {} so far", e.what(), failures_);
        continue;
      }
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
  const SampleFormatter formatter_;
  const std::size_t max_items_;
  std::vector<std::uint8_t> bytes_;  // of the sample taken; its capacity is kept
  std::size_t failures_{0};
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

// ---- SampleFormatter --------------------------------------------------------

struct SampleFormatter::Layouts {
  explicit Layouts(const ftypes::DynamicType_ptr& type) : set(type) {}
  LayoutSet set;
};

SampleFormatter::SampleFormatter(const ftypes::DynamicType_ptr& type) {
  const auto t = resolved(type);
  if (!t || t->get_kind() != ftypes::TK_STRUCTURE)
    throw TopicError(fmt::format("type {} is not a struct", t ? t->get_name() : std::string("(none)")));
  layouts_ = std::make_unique<const Layouts>(t);
}

SampleFormatter::~SampleFormatter() = default;
SampleFormatter::SampleFormatter(SampleFormatter&&) noexcept = default;
SampleFormatter& SampleFormatter::operator=(SampleFormatter&&) noexcept = default;

std::string SampleFormatter::format(const std::uint8_t* cdr, std::size_t size, std::size_t max_items) const {
  CdrReader in(cdr, size);
  std::string out;
  Decoder(in, max_items).members(layouts_->set.root(), 0, out);
  return out;
}

std::string format_sample(const std::vector<std::uint8_t>& cdr, const ftypes::DynamicType_ptr& type,
                          std::size_t max_items) {
  const auto t = resolved(type);
  if (!t || t->get_kind() != ftypes::TK_STRUCTURE) return "<not a struct>\n";
  return SampleFormatter(t).format(cdr.data(), cdr.size(), max_items);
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
  if (resolved(type)->get_kind() != ftypes::TK_STRUCTURE)
    throw TopicError(fmt::format("'{}' has type {}, which is not a struct: tiago_topic cannot decode it",
                                 user_topic(topic), dds_type));
  EchoListener listener(SampleFormatter(type), options.max_items);
  Reader reader(node, topic, fdds::TypeSupport(new RawType(dds_type)), reader_qos(writers), &listener);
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
