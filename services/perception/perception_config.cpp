#include "services/perception/perception_config.hpp"

#include <set>

namespace tiago::perception {

std::filesystem::path default_perception_file() {
  return std::filesystem::path(TIAGO_SOURCE_DIR) / "deploy/config/perception.yaml";
}

PerceptionConfig load_perception_config(const std::filesystem::path& path) {
  auto c = config::load<PerceptionConfig>(path.string());
  if (c.classes.empty()) throw config::ConfigError(path.string(), "classes", "at least one object class");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < c.classes.size(); ++i)
    if (c.classes[i].label.empty() || !labels.insert(c.classes[i].label).second)
      throw config::ConfigError(path.string(), fmt::format("classes[{}].label", i), "a label of its own");
  const auto& h = c.height_map;
  if (!(h.max[0] > h.min[0] && h.max[1] > h.min[1]))
    throw config::ConfigError(path.string(), "height_map.max", "above height_map.min in x and in y");
  if (!(h.max_range > h.min_range))
    throw config::ConfigError(path.string(), "height_map.max_range", "above height_map.min_range");
  return c;
}

}  // namespace tiago::perception
