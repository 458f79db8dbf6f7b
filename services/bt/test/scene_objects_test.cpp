#include "services/bt/scene_objects.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace tiago::bt {
namespace {

places::Places worktop_and_table() {
  places::Places p;
  p.surfaces.push_back({"counter_top", "worktop", {1.45, -0.8}, {2.15, 1.6}, 0.89});
  p.surfaces.push_back({"table_top", "placement", {-1.0, -2.0}, {0.0, -0.5}, 0.75});
  return p;
}

bool has(const std::vector<manipulation::SceneObject>& objects, const std::string& name) {
  return std::any_of(objects.begin(), objects.end(), [&](const auto& o) { return o.name == name; });
}

TEST(SceneObjects, AJarCarriedAwayIsNoObstacleWhereItStoodButWhereItWasPlaced) {
  const auto places = worktop_and_table();
  const ObjectSizes sizes;
  // Two jars 0.15 m apart on the worktop, a box behind them.
  const std::vector<Sighting> seen = {{"jam_red", false, {1.57, 0.90, 0.948}},
                                      {"jam_purple", false, {1.72, 0.93, 0.948}},
                                      {"cereal_blue", true, {1.95, 0.90, 1.04}}};
  const Eigen::Vector3d purple(1.72, 0.93, 0.948);
  auto objects = scene_objects(seen, purple, places, {}, {}, sizes);
  EXPECT_FALSE(has(objects, "jam_purple")) << "the target";
  EXPECT_TRUE(has(objects, "jam_red"));
  EXPECT_TRUE(has(objects, "cereal_blue"));
  // jam_red carried to the table: its old track stays, and is gone.
  objects = scene_objects(seen, purple, places, {"jam_red"}, {{-0.55, -0.63}}, sizes);
  EXPECT_FALSE(has(objects, "jam_red"));
  EXPECT_TRUE(has(objects, "cereal_blue"));
  ASSERT_TRUE(has(objects, "a jar placed before"));
  const auto placed = *std::find_if(objects.begin(), objects.end(),
                                    [](const auto& o) { return o.name == "a jar placed before"; });
  EXPECT_EQ(placed.centre, Eigen::Vector2d(-0.55, -0.63));
  EXPECT_NEAR(placed.top, 0.75 + sizes.jar_height, 1e-12);
}

TEST(SceneObjects, ATrackInMidAirOrAnotherTrackOfTheTargetIsNoObstacle) {
  const auto places = worktop_and_table();
  const std::vector<Sighting> seen = {{"honey", false, {1.60, -0.07, 0.948}},
                                      {"honey", false, {1.60, 0.10, 0.948}},   // a ghost of the target
                                      {"jam_red", false, {1.20, 0.0, 1.30}}};  // seen while carried
  const auto objects = scene_objects(seen, {1.60, -0.07, 0.948}, places, {}, {}, ObjectSizes{});
  EXPECT_TRUE(objects.empty()) << objects.size() << " objects";
}

}  // namespace
}  // namespace tiago::bt
