#include "common/dds/action.hpp"

#include <atomic>
#include <chrono>

namespace tiago::dds {

std::string unique_client_name(const std::string& node_name) {
  static std::atomic<int> counter{0};
  const auto t = std::chrono::system_clock::now().time_since_epoch();
  return fmt::format("{}/{}/{:x}/{}", node_name, ::getpid(),
                     std::chrono::duration_cast<std::chrono::microseconds>(t).count() & 0xffffffffff, counter++);
}

}  // namespace tiago::dds
