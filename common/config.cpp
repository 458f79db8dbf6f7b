#include "common/config.hpp"

namespace tiago::config {

YAML::Node read_yaml_file(const std::filesystem::path& path) {
  try {
    return YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw ConfigError(path.string(), "", "cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path.string(), "", fmt::format("not valid YAML: {}", e.what()));
  }
}

}  // namespace tiago::config
