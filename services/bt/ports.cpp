#include "services/bt/ports.hpp"

#include <cxxabi.h>

#include <charconv>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace tiago::bt {
namespace {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

template <class T>
T parse_number(std::string_view text, const char* expected) {
  const std::string_view t = trim(text);
  T value{};
  const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || error != std::errc{} || end != t.data() + t.size())
    throw std::invalid_argument("expected " + std::string(expected) + ", got '" + std::string(text) + "'");
  return value;
}

}  // namespace

std::string type_name(std::type_index type) {
  // The demangled names of these are long (std::__cxx11::basic_string<...>).
  if (type == typeid(std::string)) return "std::string";
  if (type == typeid(std::vector<double>)) return "std::vector<double>";
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(type.name(), nullptr, nullptr, &status), std::free);
  return status == 0 && name ? std::string(name.get()) : std::string(type.name());
}

bool FromString<bool>::convert(std::string_view text) {
  const std::string_view t = trim(text);
  if (t == "true" || t == "1") return true;
  if (t == "false" || t == "0") return false;
  throw std::invalid_argument("expected true or false, got '" + std::string(text) + "'");
}

int FromString<int>::convert(std::string_view text) { return parse_number<int>(text, "an integer"); }

double FromString<double>::convert(std::string_view text) { return parse_number<double>(text, "a number"); }

std::vector<double> FromString<std::vector<double>>::convert(std::string_view text) {
  std::vector<double> values;
  if (trim(text).empty()) return values;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find_first_of(";,", begin);
    const std::string_view item = text.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin);
    try {
      values.push_back(parse_number<double>(item, "a number"));
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument("expected numbers separated by ';' or ',', got '" + std::string(text) + "'");
    }
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
  return values;
}

bool is_blackboard_reference(std::string_view value) {
  return value.size() >= 2 && value.front() == '{' && value.back() == '}';
}

}  // namespace tiago::bt
