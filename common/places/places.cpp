#include "common/places/places.hpp"

#include "common/config.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace tiago::places {

template <class V> void Surface::visit(V& v) {
  v("name", name);
  v("role", role, config::OneOf{{"worktop", "placement", "other"}});
  v("min", min, config::Numbers{2, -1e3, 1e3});
  v("max", max, config::Numbers{2, -1e3, 1e3});
  v("height", height, config::Range{1e-3, 2.5});
}

bool Surface::contains(const Eigen::Vector2d& p, double inset) const {
  return p.x() >= min[0] + inset && p.x() <= max[0] - inset && p.y() >= min[1] + inset && p.y() <= max[1] - inset;
}

double Surface::distance(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = (lo() - p).cwiseMax(p - hi()).cwiseMax(0.0);
  return d.norm();
}

std::vector<const Surface*> Places::with_role(const std::string& role) const {
  std::vector<const Surface*> out;
  for (const auto& s : surfaces)
    if (s.role == role) out.push_back(&s);
  return out;
}

const Surface& Places::placement() const { return *with_role("placement").front(); }

const Surface* Places::under(const Eigen::Vector2d& p) const {
  for (const auto& s : surfaces)
    if (s.contains(p)) return &s;
  return nullptr;
}

const Surface* Places::standing_on(const Eigen::Vector3d& centre, double half_height, double tolerance) const {
  const auto* s = under(centre.head<2>());
  return s && std::abs(centre.z() - half_height - s->height) <= tolerance ? s : nullptr;
}

std::filesystem::path default_places_file() {
  return std::filesystem::path(TIAGO_SOURCE_DIR) / "deploy" / "places" / "kitchen.yaml";
}

namespace {

Places checked(Places p, const std::string& file) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < p.surfaces.size(); ++i) {
    const auto& s = p.surfaces[i];
    const std::string key = fmt::format("surfaces[{}]", i);
    if (s.name.empty()) throw config::ConfigError(file, key + ".name", "every surface needs a name");
    if (!names.insert(s.name).second) throw config::ConfigError(file, key + ".name", "'" + s.name + "' repeats");
    if (s.min.size() != 2 || s.max.size() != 2)
      throw config::ConfigError(file, key, "'" + s.name + "' needs min and max");
    if (!(s.max[0] > s.min[0] && s.max[1] > s.min[1]))
      throw config::ConfigError(file, key, fmt::format("'{}': max ({}, {}) is not above min ({}, {})", s.name,
                                                       s.max[0], s.max[1], s.min[0], s.min[1]));
  }
  const auto placements = p.with_role("placement").size();
  if (placements != 1)
    throw config::ConfigError(file, "surfaces",
                              fmt::format("exactly one surface must have role 'placement', found {}", placements));
  return p;
}

}  // namespace

Places load_places(const std::filesystem::path& path) {
  return checked(config::load<Places>(path), path.string());
}

Places parse_places(const std::string& text, const std::string& name) {
  return checked(config::from_string<Places>(text, name), name);
}

}  // namespace tiago::places
