#include "services/bt/scene_objects.hpp"

#include <algorithm>

namespace tiago::bt {

bool carried_away(const std::vector<std::string>& carried, const std::string& label) {
  return std::find(carried.begin(), carried.end(), label) != carried.end();
}

std::vector<manipulation::SceneObject> scene_objects(const std::vector<Sighting>& seen, const Eigen::Vector3d& target,
                                                     const places::Places& places,
                                                     const std::vector<std::string>& carried,
                                                     const std::vector<Eigen::Vector2d>& placed,
                                                     const ObjectSizes& sizes) {
  // The target is no obstacle, nor is any other track of its label (a part
  // of it seen from aside, a ghost): as the manipulation service has it.
  std::string target_label;
  for (const auto& s : seen)
    if ((s.position.head<2>() - target.head<2>()).norm() < sizes.same_object) target_label = s.label;
  std::vector<manipulation::SceneObject> out;
  for (const auto& s : seen) {
    const double height = s.box ? sizes.box_height : sizes.jar_height;
    if ((s.position.head<2>() - target.head<2>()).norm() < sizes.same_object ||
        !places.standing_on(s.position, height / 2))
      continue;
    if ((!target_label.empty() && s.label == target_label) || carried_away(carried, s.label)) continue;
    out.push_back({s.label, s.position.head<2>(), s.box ? sizes.box_radius : sizes.jar_radius,
                   s.position.z() + height / 2});
  }
  for (const auto& at : placed)
    if (const auto* surface = places.under(at); surface && (at - target.head<2>()).norm() >= sizes.same_object)
      out.push_back({"a jar placed before", at, sizes.jar_radius, surface->height + sizes.jar_height});
  return out;
}

}  // namespace tiago::bt
