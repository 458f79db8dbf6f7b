#pragma once
/// @file
/// Typed configuration loaded from YAML and validated once, at start-up.
///
/// A config is a plain struct whose members carry their defaults. Its
/// `visit` function names every key once:
///
///     struct ControllerConfig {
///       double p1{4.0};
///       double p2{2.0};
///       template <class V> void visit(V& v) {
///         v("p1", p1, tiago::config::AtLeast{0.0});
///         v("p2", p2, tiago::config::AtLeast{0.0});
///       }
///     };
///     auto cfg = tiago::config::load<ControllerConfig>("nav.yaml");
///
/// Loading rejects, naming the file, the key and what was expected: a key
/// the struct does not know, a value of the wrong type, a number that is
/// not finite (.inf and .nan: no key takes them) and a value out of range.
/// Keys that are absent keep their defaults. An error inside a list's item
/// names the item too, by its `name` or `object` key.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

namespace tiago::config {

/// Bad configuration: what() names the file, the key and the expectation.
/// Programs exit with code 2 on it (see tiago::run_main).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& what)
      : std::runtime_error(fmt::format("{}: {}: {}", file, key.empty() ? "(top level)" : key, what)),
        file_(file), key_(key) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

/// No constraint on the value.
struct Any {
  template <class T> std::optional<std::string> check(const T&) const { return std::nullopt; }
};

/// lo <= value <= hi.
struct Range {
  double lo;
  double hi;
  template <class T>
    requires std::is_arithmetic_v<T>
  std::optional<std::string> check(const T& v) const {
    if (double(v) >= lo && double(v) <= hi) return std::nullopt;
    return fmt::format("expected a value in [{}, {}], got {}", lo, hi, v);
  }
};

/// value >= lo.
struct AtLeast {
  double lo;
  template <class T>
    requires std::is_arithmetic_v<T>
  std::optional<std::string> check(const T& v) const {
    if (double(v) >= lo) return std::nullopt;
    return fmt::format("expected a value of at least {}, got {}", lo, v);
  }
};

/// value > lo.
struct GreaterThan {
  double lo;
  template <class T>
    requires std::is_arithmetic_v<T>
  std::optional<std::string> check(const T& v) const {
    if (double(v) > lo) return std::nullopt;
    return fmt::format("expected a value greater than {}, got {}", lo, v);
  }
};

/// The value is one of a fixed set of strings.
struct OneOf {
  std::vector<std::string> allowed;
  std::optional<std::string> check(const std::string& v) const {
    for (const auto& a : allowed) if (a == v) return std::nullopt;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    return fmt::format("expected one of {{{}}}, got '{}'", list, v);
  }
};

/// A list of exactly `n` numbers, each in [lo, hi].
struct Numbers {
  std::size_t n;
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  std::optional<std::string> check(const std::vector<double>& v) const {
    if (v.size() != n) return fmt::format("expected a list of {} numbers, got {}", n, v.size());
    for (double x : v)
      if (!(x >= lo && x <= hi)) return fmt::format("expected numbers in [{}, {}], got {}", lo, hi, x);
    return std::nullopt;
  }
};

namespace detail {

template <class T> struct is_vector : std::false_type {};
template <class T> struct is_vector<std::vector<T>> : std::true_type {};
template <class T> struct is_map : std::false_type {};
template <class T> struct is_map<std::map<std::string, T>> : std::true_type {};

template <class T, class = void> struct has_visit : std::false_type {};
template <class T>
struct has_visit<T, std::void_t<decltype(std::declval<T&>().visit(std::declval<int&>()))>>
    : std::true_type {};

template <class T> std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean (true/false)";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (is_vector<T>::value) return "a list";
  else if constexpr (is_map<T>::value) return "a mapping";
  else return "a mapping";
}

}  // namespace detail

/// Walks a YAML node with a config struct's visit(); used by load().
class Reader {
 public:
  Reader(std::string file, YAML::Node node, std::string prefix)
      : file_(std::move(file)), node_(std::move(node)), prefix_(std::move(prefix)) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
      throw ConfigError(file_, prefix_, "expected a mapping of keys to values");
    const bool list_item = !prefix_.empty() && prefix_.back() == ']';
    if (list_item && node_ && node_.IsMap())
      for (const char* k : {"name", "object"})
        if (node_[k] && node_[k].IsScalar()) {
          item_ = fmt::format(" (in '{}')", node_[k].Scalar());
          break;
        }
  }

  template <class T, class Check = Any>
  void operator()(const std::string& key, T& value, const Check& check = {}) {
    seen_.insert(key);
    if (!node_ || node_.IsNull()) return;
    YAML::Node child = node_[key];
    if (!child) return;
    read(child, key_path(key), value);
    if (auto problem = check_value(check, value)) fail(key_path(key), *problem);
  }

  /// Throws on keys present in the YAML that visit() did not name.
  void reject_unknown_keys() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      auto k = kv.first.as<std::string>();
      if (!seen_.count(k)) {
        std::string known;
        for (const auto& s : seen_) known += (known.empty() ? "" : ", ") + s;
        fail(key_path(k), fmt::format("unknown key (known keys: {})", known));
      }
    }
  }

 private:
  std::string key_path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ConfigError(file_, path, what + item_);
  }

  template <class Check, class T>
  static std::optional<std::string> check_value(const Check& check, const T& value) {
    if constexpr (requires { check.check(value); }) return check.check(value);
    else return std::nullopt;
  }

  template <class T> void read(const YAML::Node& n, const std::string& path, T& out) {
    if constexpr (detail::has_visit<T>::value) {
      Reader sub(file_, n, path);
      out.visit(sub);
      sub.reject_unknown_keys();
    } else if constexpr (detail::is_map<T>::value) {
      if (!n.IsMap()) fail(path, "expected a mapping");
      T result;
      for (const auto& kv : n) {
        const auto key = kv.first.as<std::string>();
        typename T::mapped_type item{};
        read(kv.second, path + "." + key, item);
        result[key] = std::move(item);
      }
      out = std::move(result);
    } else if constexpr (detail::is_vector<T>::value) {
      if (!n.IsSequence()) fail(path, "expected a list");
      T result;
      for (std::size_t i = 0; i < n.size(); ++i) {
        typename T::value_type item{};
        read(n[i], fmt::format("{}[{}]", path, i), item);
        result.push_back(std::move(item));
      }
      out = std::move(result);
    } else {
      if (!n.IsScalar()) fail(path, "expected " + detail::type_name<T>());
      try {
        if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
          // yaml-cpp accepts 2.5 as an int by truncation on some paths: refuse it.
          auto text = n.Scalar();
          if (text.find_first_of(".eE") != std::string::npos && text.rfind("0x", 0) != 0)
            throw YAML::BadConversion(n.Mark());
        }
        out = n.as<T>();
      } catch (const YAML::BadConversion&) {
        fail(path, fmt::format("expected {}, got '{}'", detail::type_name<T>(), n.Scalar()));
      }
      if constexpr (std::is_floating_point_v<T>)
        if (!std::isfinite(out)) fail(path, fmt::format("expected a finite number, got '{}'", n.Scalar()));
    }
  }

  std::string file_;
  YAML::Node node_;
  std::string prefix_;
  std::string item_;  ///< " (in 'honey_jar')": the list item this mapping is, for messages
  std::set<std::string> seen_;
};

/// Parses `node` (read from `file`, used in messages) into a T with defaults.
/// @throws ConfigError on unknown keys, wrong types or values out of range.
template <class T> T from_yaml(const YAML::Node& node, const std::string& file) {
  T cfg{};
  Reader reader(file, node, "");
  cfg.visit(reader);
  reader.reject_unknown_keys();
  return cfg;
}

/// Parses YAML text; `name` stands for the file in messages.
template <class T> T from_string(const std::string& text, const std::string& name = "<string>") {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, "", fmt::format("not valid YAML: {}", e.what()));
  }
  return from_yaml<T>(node, name);
}

/// Reads and parses a YAML file.
/// @throws ConfigError if the file is missing or not YAML.
YAML::Node read_yaml_file(const std::filesystem::path& path);

/// Loads a config file. An empty path gives the defaults.
/// @throws ConfigError if the file is missing, not YAML or not valid for T.
template <class T> T load(const std::filesystem::path& path) {
  if (path.empty()) return T{};
  return from_yaml<T>(read_yaml_file(path), path.string());
}

/// Loads the mapping under `section` of a file (one file may hold several
/// services' configs). An absent section gives the defaults; keys are
/// reported as `section.key`.
template <class T> T load_section(const std::filesystem::path& path, const std::string& section) {
  if (path.empty()) return T{};
  T cfg{};
  Reader reader(path.string(), read_yaml_file(path)[section], section);
  cfg.visit(reader);
  reader.reject_unknown_keys();
  return cfg;
}

}  // namespace tiago::config
