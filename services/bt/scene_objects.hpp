#pragma once
/// @file
/// Which detections are obstacles for the arm at a piece of work, as the
/// choosing nodes see them: the objects standing on a surface, but not the
/// target, nor any other track of its label, nor the old tracks of a jar
/// carried away; and the jars placed in this run, whether or not the camera
/// has seen them there yet. Knows nothing of DDS.

#include "common/places/places.hpp"
#include "services/manipulation/arm_scene.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace tiago::bt {

/// A detection as the choosing nodes read it.
struct Sighting {
  std::string label;
  bool box{false};                         ///< a cereal box, else a jar
  Eigen::Vector3d position{0, 0, 0};       ///< world, m: the centre the camera estimated
};

struct ObjectSizes {
  double jar_radius{0.045}, jar_height{0.115};  ///< m, the world's jars
  double box_radius{0.04}, box_height{0.30};    ///< m: a box's half thickness (its yaw is not detected)
  double same_object{0.08};                     ///< m: a detection this near the target is the target
};

/// The obstacles for work at `target` (the jar to grasp; a spot to place
/// on has none). `carried`: the labels of the jars carried to the table in
/// this run, whose tracks stay where the camera last saw them, where they
/// stood before (level 3, seed 29: the old track of a jar carried away left
/// no room to grasp the jar beside it); `placed`: where they stand now.
std::vector<manipulation::SceneObject> scene_objects(const std::vector<Sighting>& seen, const Eigen::Vector3d& target,
                                                     const places::Places& places,
                                                     const std::vector<std::string>& carried,
                                                     const std::vector<Eigen::Vector2d>& placed,
                                                     const ObjectSizes& sizes);

/// Whether `label` is one of `carried`.
bool carried_away(const std::vector<std::string>& carried, const std::string& label);

}  // namespace tiago::bt
