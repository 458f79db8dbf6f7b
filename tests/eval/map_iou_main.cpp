// tiago_map_iou: how well a map file agrees with the world file.
#include "common/main.hpp"
#include "services/mapping/map_io.hpp"
#include "tests/eval/world_raster.hpp"

#include <fmt/format.h>

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_map_iou: compares a map (ROS map_server YAML + PGM) with the world file cut at the lidar's height.\n"
      "Prints the intersection-over-union of occupied cells against the world's visible surface and the\n"
      "fraction of the floor the map knows, as FIGURE lines. Exits 1 if the IoU is under --min-iou."};
  std::string map_file, world_file, picture;
  double height = tiago::eval::kLidarHeight, min_iou = 0;
  app.add_option("--map", map_file, "map YAML written by tiago_mapping")->required()->check(CLI::ExistingFile);
  app.add_option("--world", world_file, "world file (default deploy/worlds/kitchen.yaml)")->check(CLI::ExistingFile);
  app.add_option("--height", height, "height of the cut, m (the lidar's: 0.0985 - 0.004)")->check(CLI::Range(0.0, 3.0));
  app.add_option("--picture", picture,
                 "write the comparison as a PNG: green surface found, blue missed, red wrong, white known floor");
  app.add_option("--min-iou", min_iou, "fail (exit 1) under this IoU")->check(CLI::Range(0.0, 1.0));
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_map_iou", [&] {
    const auto world = tiago::sim::load_world(world_file.empty() ? tiago::sim::default_world_file() : std::filesystem::path(world_file));
    const auto map = tiago::mapping::load_map(map_file);
    const auto raster = tiago::eval::rasterise(world, map.info, height);
    const Eigen::Vector2d start(world.robot_start.x, world.robot_start.y);
    const auto a = tiago::eval::compare(map, raster, start);
    if (!picture.empty()) tiago::eval::write_comparison_png(picture, map, raster, start);
    fmt::print("map {}: {} x {} cells of {} m; {} occupied, {} visible world surface cells, {} in both\n", map_file,
               map.info.width, map.info.height, map.info.resolution, a.map_occupied, a.world_visible, a.both);
    fmt::print("FIGURE map_iou {:.3f} ratio\nFIGURE map_floor_coverage {:.3f} ratio\n", a.iou, a.coverage);
    if (a.iou < min_iou) {
      fmt::print(stderr, "tiago_map_iou: IoU {:.3f} is under {:.3f}\n", a.iou, min_iou);
      return tiago::kExitFailure;
    }
    return 0;
  });
}
