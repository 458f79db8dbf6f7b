#pragma once
/// @file
/// Ports: the named inputs and outputs that a node type declares, and the
/// conversion of the literal strings written in the XML to a port's type.
/// A port's value in the XML is either a literal (`msec="500"`) or a
/// blackboard reference in braces (`goal="{waypoint}"`).

#include <any>
#include <concepts>
#include <functional>
#include <string>
#include <string_view>
#include <typeindex>
#include <vector>

namespace tiago::bt {

/// The readable name of a C++ type for error messages: "double",
/// "std::string", "std::vector<double>", else the demangled name.
std::string type_name(std::type_index type);
template <class T>
std::string type_name() {
  return type_name(std::type_index(typeid(T)));
}

/// Converts a literal from the XML to T. Specialised below for std::string,
/// bool, int, double and std::vector<double>; specialise it for a type of
/// your own (e.g. a pose written "x;y;theta") to allow literals of that
/// type. A type without a specialisation can only be given as a {key}.
/// `convert` throws std::invalid_argument saying what was expected.
template <class T>
struct FromString {};

template <>
struct FromString<std::string> {
  static std::string convert(std::string_view text) { return std::string(text); }
};
/// "true", "false", "1" or "0".
template <>
struct FromString<bool> {
  static bool convert(std::string_view text);
};
/// A decimal integer, nothing else around it (spaces are trimmed).
template <>
struct FromString<int> {
  static int convert(std::string_view text);
};
/// A decimal number ("0.5", "-2", "1e-3").
template <>
struct FromString<double> {
  static double convert(std::string_view text);
};
/// Numbers separated by ';' or ',' ("1.5;-2" is a 2D point, as in
/// BehaviorTree.CPP); the empty string is the empty list.
template <>
struct FromString<std::vector<double>> {
  static std::vector<double> convert(std::string_view text);
};

template <class T>
concept ConvertibleFromString = requires(std::string_view text) {
  { FromString<T>::convert(text) } -> std::convertible_to<T>;
};

enum class PortDirection { kInput, kOutput, kInOut };

/// One port of a node type.
struct PortInfo {
  std::string name;
  PortDirection direction{PortDirection::kInput};
  std::type_index type{typeid(void)};
  std::string description;
  /// The value of an input port that the XML leaves out; empty: the port is
  /// required. Output ports are never required: an output left out is not
  /// written.
  std::any default_value;
  /// Literal -> value of `type`; empty if the type takes only {key}s.
  std::function<std::any(std::string_view)> from_string;

  bool required() const { return direction != PortDirection::kOutput && !default_value.has_value(); }
};

using PortList = std::vector<PortInfo>;

namespace detail {
template <class T>
PortInfo make_port(std::string name, PortDirection direction, std::string description) {
  PortInfo port;
  port.name = std::move(name);
  port.direction = direction;
  port.type = std::type_index(typeid(T));
  port.description = std::move(description);
  if constexpr (ConvertibleFromString<T>) {
    port.from_string = [](std::string_view text) { return std::any(T(FromString<T>::convert(text))); };
  }
  return port;
}
}  // namespace detail

/// A required input port.
template <class T>
PortInfo input_port(std::string name, std::string description = {}) {
  return detail::make_port<T>(std::move(name), PortDirection::kInput, std::move(description));
}

/// An optional input port that reads `default_value` when the XML omits it.
template <class T>
PortInfo input_port(std::string name, T default_value, std::string description) {
  PortInfo port = detail::make_port<T>(std::move(name), PortDirection::kInput, std::move(description));
  port.default_value = std::move(default_value);
  return port;
}

/// An output port; in the XML it must be a {key}.
template <class T>
PortInfo output_port(std::string name, std::string description = {}) {
  return detail::make_port<T>(std::move(name), PortDirection::kOutput, std::move(description));
}

/// A port that is read and written; required, and in the XML a {key}.
template <class T>
PortInfo bidirectional_port(std::string name, std::string description = {}) {
  return detail::make_port<T>(std::move(name), PortDirection::kInOut, std::move(description));
}

/// True for "{key}", the blackboard reference syntax.
bool is_blackboard_reference(std::string_view value);

}  // namespace tiago::bt
