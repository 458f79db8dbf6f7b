#include "common/text.hpp"

#include <cctype>

namespace tiago::text {

std::string numbers_as_hash(std::string_view s) {
  const auto digit = [&](std::size_t i) { return i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); };
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const bool sign = s[i] == '-' && digit(i + 1);
    if (!sign && !digit(i)) {
      out += s[i++];
      continue;
    }
    i += sign ? 2 : 1;
    while (digit(i) || (i < s.size() && (s[i] == '.' || s[i] == 'e')) ||
           (i < s.size() && (s[i] == '-' || s[i] == '+') && s[i - 1] == 'e' && digit(i + 1)))
      ++i;
    out += '#';
  }
  return out;
}

}  // namespace tiago::text
