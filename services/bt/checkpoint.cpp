#include "services/bt/checkpoint.hpp"

#include "common/config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace tiago::bt {

namespace {

using nlohmann::json;

json jar_json(const Checkpoint::Jar& j) {
  json o{{"label", j.label}, {"base", j.base}};
  o["robot"] = j.robot ? json(*j.robot) : json(nullptr);
  return o;
}

Checkpoint::Jar jar_from(const json& o) {
  Checkpoint::Jar j;
  j.label = o.at("label").get<std::string>();
  j.base = o.at("base").get<std::vector<double>>();
  if (j.base.size() != 3) throw std::runtime_error("a jar's 'base' needs x, y and z");
  if (!o.at("robot").is_null()) j.robot = o.at("robot").get<std::array<double, 3>>();
  return j;
}

json optional_jar(const std::optional<Checkpoint::Jar>& j) { return j ? jar_json(*j) : json(nullptr); }

std::optional<Checkpoint::Jar> optional_jar_from(const json& o, const char* key) {
  if (!o.contains(key) || o.at(key).is_null()) return std::nullopt;
  return jar_from(o.at(key));
}

}  // namespace

std::string describe(const Checkpoint& c) {
  std::vector<std::string> parts{c.carried.empty() ? "nothing carried"
                                                   : fmt::format("carried {}", fmt::join(c.carried, ", "))};
  if (!c.given_up.empty()) parts.push_back(fmt::format("gave up {}", fmt::join(c.given_up, ", ")));
  parts.push_back(fmt::format("{} spot(s) used", c.placed.size()));
  if (c.held) parts.push_back(c.held->label + " in the hand");
  if (c.grasping) parts.push_back("a grasp of " + c.grasping->label + " under way");
  return fmt::format("{}", fmt::join(parts, "; "));
}

std::string to_json(const Checkpoint& c) {
  json o{{"carried", c.carried}, {"given_up", c.given_up}, {"placed", c.placed}};
  o["held"] = optional_jar(c.held);
  o["grasping"] = optional_jar(c.grasping);
  return o.dump(2) + "\n";
}

Checkpoint checkpoint_from_json(const std::string& text) {
  try {
    const auto o = json::parse(text);
    Checkpoint c;
    c.carried = o.at("carried").get<std::vector<std::string>>();
    c.given_up = o.at("given_up").get<std::vector<std::string>>();
    c.placed = o.at("placed").get<std::vector<std::array<double, 2>>>();
    c.held = optional_jar_from(o, "held");
    c.grasping = optional_jar_from(o, "grasping");
    return c;
  } catch (const json::exception& e) {
    throw std::runtime_error(e.what());
  }
}

void save_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  auto tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp);
    out << to_json(c);
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " + ec.message());
}

std::optional<Checkpoint> load_checkpoint(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) return std::nullopt;
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw config::ConfigError(file.string(), "", "cannot read the checkpoint");
  try {
    return checkpoint_from_json(text.str());
  } catch (const std::runtime_error& e) {
    throw config::ConfigError(file.string(), "", std::string("not a tiago_bt checkpoint: ") + e.what());
  }
}

}  // namespace tiago::bt
