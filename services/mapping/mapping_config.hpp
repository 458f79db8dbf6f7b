#pragma once
/// @file
/// tiago_mapping's settings (deploy/config/mapping.yaml) and their checks.
/// Knows nothing of DDS.

#include "services/mapping/cspace.hpp"

#include <string>
#include <vector>

namespace tiago::mapping {

struct MappingConfig {
  double resolution{0.025};                ///< m per cell
  std::vector<double> min{-2.5, -4.2};     ///< m, the rectangle mapped at first (the kitchen's)
  std::vector<double> max{2.5, 1.95};      ///< m
  bool grow{true};                         ///< extend the grid when a beam ends outside it
  double publish_period{0.25};             ///< s of simulation time between map publications
  /// m beyond the footprint radius (the tucked elbow reaches 0.405 m from the centre)
  double margin{0.08};
  /// m beyond the footprint radius within which the robot may still pass
  /// (the cspace's pass-only band, up to `margin`); at most `margin`
  double pass_margin{0.03};
  double cost_radius{0.6};                 ///< m from an obstacle where the cost gradient ends
  double cost_scaling{6.0};                ///< 1/m
  /// See deploy/config/mapping.yaml: unseen cells stay -1 for the planner to tell apart.
  bool unknown_is_obstacle{false};
  std::string robot;                       ///< robot description; empty: deploy/robots/tiago.yaml
  /// The room's surfaces, solid in the cspace; empty: deploy/places/kitchen.yaml.
  std::string places;
  std::string load;                        ///< map YAML to start from; empty: an empty map
  std::string save;                        ///< map YAML to write (atomically) at each save and on exit
  double save_period{5.0};                 ///< s of simulation time between saves; 0: only on exit
  bool lockstep{true};                     ///< take part in the simulator's lockstep
  SeenLayerConfig seen_layer;              ///< what the head camera saw (perception's height_map) in the cspace

  template <class V> void visit(V& v);
};

/// deploy/config/mapping.yaml's settings ("" for the defaults).
/// @throws config::ConfigError for a bad file, key or value, naming it;
/// a `pass_margin` above `margin` is one.
MappingConfig load_mapping_config(const std::string& path);

}  // namespace tiago::mapping
