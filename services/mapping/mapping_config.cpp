#include "services/mapping/mapping_config.hpp"

#include "common/config.hpp"

#include <fmt/format.h>

namespace tiago::mapping {

template <class V> void MappingConfig::visit(V& v) {
  v("resolution", resolution, config::Range{0.005, 1.0});
  v("min", min, config::Numbers{2});
  v("max", max, config::Numbers{2});
  v("grow", grow);
  v("publish_period", publish_period, config::GreaterThan{0});
  v("margin", margin, config::Range{0, 1});
  v("pass_margin", pass_margin, config::Range{0, 1});
  v("cost_radius", cost_radius, config::Range{0, 5});
  v("cost_scaling", cost_scaling, config::AtLeast{0});
  v("unknown_is_obstacle", unknown_is_obstacle);
  v("robot", robot);
  v("places", places);
  v("load", load);
  v("save", save);
  v("save_period", save_period, config::AtLeast{0});
  v("lockstep", lockstep);
  v("seen_layer", seen_layer);
}

MappingConfig load_mapping_config(const std::string& path) {
  auto c = config::load<MappingConfig>(path);
  if (c.pass_margin > c.margin)
    throw config::ConfigError(path, "pass_margin", fmt::format("must be at most margin ({}), not {}", c.margin,
                                                               c.pass_margin));
  return c;
}

}  // namespace tiago::mapping
