#pragma once
/// @file
/// tiago_perception's settings (deploy/config/perception.yaml).

#include "services/perception/colour_segmentation.hpp"
#include "services/perception/height_map.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace tiago::perception {

struct PerceptionConfig {
  std::vector<ColourClass> classes;
  double track_gate{0.08};  ///< m
  /// A track is forgotten after this many images running saw more than
  /// `empty_beyond` m past its place (a jar carried away), images.
  int forget_after{3};
  double empty_beyond{0.06};  ///< m: a jar's radius and the depth's noise
  std::string robot;        ///< robot description; empty: deploy/robots/tiago.yaml
  bool lockstep{true};
  std::string snapshot_dir;  ///< a picture of the frame into here at each new track; empty: none
  HeightMapConfig height_map;  ///< what `height_map` covers and how frames build it

  template <class V> void visit(V& v) {
    v("classes", classes);
    v("track_gate", track_gate, config::Range{0.001, 1});
    v("forget_after", forget_after, config::Range{1, 1000});
    v("empty_beyond", empty_beyond, config::Range{0.0, 1.0});
    v("robot", robot);
    v("lockstep", lockstep);
    v("height_map", height_map);
  }
};

/// deploy/config/perception.yaml of this source tree.
std::filesystem::path default_perception_file();

/// @throws tiago::config::ConfigError naming the file and key, also when
/// there is no class to look for, a label repeats, the height map's
/// rectangle is empty or its min_range is not below its max_range.
PerceptionConfig load_perception_config(const std::filesystem::path& path = default_perception_file());

}  // namespace tiago::perception
