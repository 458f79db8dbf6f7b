#include "common/topic/cdr.hpp"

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

#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <type_traits>
#include <utility>

namespace tiago::topic {
namespace {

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

// ---- the encoder ------------------------------------------------------------

/// Writes classic CDR, little-endian, as Fast DDS 2.9 does: the 4-byte
/// encapsulation header, then each primitive aligned to its size (at most
/// 8) from the end of the header.
class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}  // CDR_LE, no options

  template <class T> void write(T v) {
    static_assert(std::endian::native == std::endian::little, "the writer writes the host's order as CDR_LE");
    align(std::min<std::size_t>(sizeof(T), 8));
    const auto at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &v, sizeof(T));
  }
  void write_string(const std::string& s) {
    write(static_cast<std::uint32_t>(s.size() + 1));  // with its NUL
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  void align(std::size_t n) {
    const std::size_t pos = bytes_.size() - 4;
    bytes_.resize(4 + ((pos + n - 1) & ~(n - 1)), 0);
  }
  std::vector<std::uint8_t> bytes_;
};

/// Walks a Layout and a YAML value together, writing CDR. A member the
/// YAML leaves out is written as its zero: 0, false, "", an empty
/// sequence, an array of zeros.
class Encoder {
 public:
  explicit Encoder(CdrWriter& out) : out_(out) {}

  void value(const Layout& t, const YAML::Node& n, const std::string& path) {
    const bool given = n.IsDefined() && !n.IsNull();
    switch (t.kind) {
      case ftypes::TK_STRUCTURE: {
        if (given && !n.IsMap()) fail(path, "expected a mapping of its members");
        if (given)
          for (const auto& kv : n) {
            const auto key = kv.first.as<std::string>();
            if (std::none_of(t.members.begin(), t.members.end(),
                             [&](const Layout::Member& m) { return m.name == key; }))
              fail(join(path, key), fmt::format("no such member (the members: {})", names(t)));
          }
        for (const auto& m : t.members) value(*m.type, given ? n[m.name] : YAML::Node(), join(path, m.name));
        return;
      }
      case ftypes::TK_SEQUENCE: {
        if (given && !n.IsSequence()) fail(path, "expected a list");
        const std::size_t size = given ? n.size() : 0;
        out_.write(static_cast<std::uint32_t>(size));
        for (std::size_t i = 0; i < size; ++i) value(*t.element, n[i], fmt::format("{}[{}]", path, i));
        return;
      }
      case ftypes::TK_ARRAY: {
        if (given && !(n.IsSequence() && n.size() == t.length))
          fail(path, fmt::format("expected a list of {} items{}", t.length,
                                 n.IsSequence() ? fmt::format(", got {}", n.size()) : std::string()));
        for (std::size_t i = 0; i < t.length; ++i)
          value(*t.element, given ? n[i] : YAML::Node(), fmt::format("{}[{}]", path, i));
        return;
      }
      default:
        if (given && !n.IsScalar()) fail(path, "expected a single value");
        scalar(t, given ? std::optional<std::string>(n.Scalar()) : std::nullopt, path);
    }
  }

 private:
  [[noreturn]] static void fail(const std::string& path, const std::string& what) {
    throw TopicError(fmt::format("{}: {}", path.empty() ? "(the message)" : path, what));
  }
  static std::string join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }
  static std::string names(const Layout& t) {
    std::string out;
    for (const auto& m : t.members) out += (out.empty() ? "" : ", ") + m.name;
    return out;
  }

  /// An integer of type T from `text`, or a reason.
  template <class T> T integer(const std::string& text, const std::string& path) {
    errno = 0;
    char* end = nullptr;
    T v{};
    if constexpr (std::is_signed_v<T>) {
      const long long x = std::strtoll(text.c_str(), &end, 0);
      if (end != text.c_str() && *end == '\0' && errno == 0 && x >= std::numeric_limits<T>::min() &&
          x <= std::numeric_limits<T>::max())
        return static_cast<T>(x);
    } else {
      const unsigned long long x = std::strtoull(text.c_str(), &end, 0);
      if (end != text.c_str() && *end == '\0' && errno == 0 && text.find('-') == std::string::npos &&
          x <= std::numeric_limits<T>::max())
        return static_cast<T>(x);
    }
    fail(path, fmt::format("expected an integer in [{}, {}], got '{}'", +std::numeric_limits<T>::min(),
                           +std::numeric_limits<T>::max(), text));
    return v;
  }

  template <class F> F real(const std::string& text, const std::string& path) {
    YAML::Node n(text);
    try {
      return n.as<F>();
    } catch (const YAML::Exception&) {
      fail(path, fmt::format("expected a number, got '{}'", text));
    }
  }

  void scalar(const Layout& t, const std::optional<std::string>& text, const std::string& path) {
    const std::string s = text.value_or("");
    const bool given = text.has_value();
    switch (t.kind) {
      case ftypes::TK_BOOLEAN: {
        bool b = false;
        if (given && !YAML::convert<bool>::decode(YAML::Node(s), b))
          fail(path, fmt::format("expected true or false, got '{}'", s));
        out_.write(static_cast<std::uint8_t>(b));
        return;
      }
      case ftypes::TK_BYTE: out_.write(given ? integer<std::uint8_t>(s, path) : std::uint8_t{0}); return;
      case ftypes::TK_CHAR8: out_.write(given ? integer<std::int8_t>(s, path) : std::int8_t{0}); return;
      case ftypes::TK_INT16: out_.write(given ? integer<std::int16_t>(s, path) : std::int16_t{0}); return;
      case ftypes::TK_INT32: out_.write(given ? integer<std::int32_t>(s, path) : std::int32_t{0}); return;
      case ftypes::TK_INT64: out_.write(given ? integer<std::int64_t>(s, path) : std::int64_t{0}); return;
      case ftypes::TK_UINT16: out_.write(given ? integer<std::uint16_t>(s, path) : std::uint16_t{0}); return;
      case ftypes::TK_UINT32: out_.write(given ? integer<std::uint32_t>(s, path) : std::uint32_t{0}); return;
      case ftypes::TK_UINT64: out_.write(given ? integer<std::uint64_t>(s, path) : std::uint64_t{0}); return;
      case ftypes::TK_FLOAT32: out_.write(given ? real<float>(s, path) : 0.0f); return;
      case ftypes::TK_FLOAT64: out_.write(given ? real<double>(s, path) : 0.0); return;
      case ftypes::TK_STRING8: out_.write_string(s); return;
      case ftypes::TK_ENUM: {
        std::uint32_t v = 0;
        if (given) {
          const auto it = std::find_if(t.enumerators.begin(), t.enumerators.end(),
                                       [&](const auto& e) { return e.second == s; });
          v = it != t.enumerators.end() ? it->first : integer<std::uint32_t>(s, path);
        }
        out_.write(v);
        return;
      }
      default:
        fail(path, fmt::format("members of type kind 0x{:02x} cannot be written", t.kind));
    }
  }

  CdrWriter& out_;
};

}  // namespace

// ---- names and types ------------------------------------------------------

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

struct detail::Layouts {
  explicit Layouts(const ftypes::DynamicType_ptr& type) : set(type) {}
  LayoutSet set;
};

namespace {

/// The Layouts of a struct type.
/// @throws TopicError if it is not a struct.
std::unique_ptr<const detail::Layouts> struct_layouts(const ftypes::DynamicType_ptr& type) {
  const auto t = resolved(type);
  if (!t || t->get_kind() != ftypes::TK_STRUCTURE)
    throw TopicError(fmt::format("type {} is not a struct", t ? t->get_name() : std::string("(none)")));
  return std::make_unique<const detail::Layouts>(t);
}

}  // namespace

SampleFormatter::SampleFormatter(const ftypes::DynamicType_ptr& type) : layouts_(struct_layouts(type)) {}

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

// ---- SampleWriter -----------------------------------------------------------

SampleWriter::SampleWriter(const ftypes::DynamicType_ptr& type) : layouts_(struct_layouts(type)) {}

SampleWriter::~SampleWriter() = default;
SampleWriter::SampleWriter(SampleWriter&&) noexcept = default;
SampleWriter& SampleWriter::operator=(SampleWriter&&) noexcept = default;

std::vector<std::uint8_t> SampleWriter::serialize(const std::string& yaml) const {
  YAML::Node node;
  try {
    node = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw TopicError(fmt::format("the message is not YAML: {}", e.what()));
  }
  CdrWriter out;
  Encoder(out).value(layouts_->set.root(), node, "");
  return out.take();
}

}  // namespace tiago::topic
