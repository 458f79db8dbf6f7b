#pragma once
/// @file
/// A 2.5-D height map of the world's floor plan built from depth images:
/// each cell holds the height (m above the floor) of the highest surface
/// the head camera saw in it, or nothing while no frame has seen it. What
/// the lidar's map misses (a chair's back, things standing on a table, a
/// worktop's overhang) shows here. The grid is grid::GridInfo's: origin at
/// the lower-left corner of cell (0, 0), row-major. Knows nothing of DDS.

#include "common/config.hpp"
#include "common/grid/grid.hpp"
#include "services/perception/object_locator.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace tiago::perception {

/// deploy/config/perception.yaml's `height_map:` section. The defaults suit
/// the stock kitchen (deploy/worlds/kitchen.yaml's `bounds`).
struct HeightMapConfig {
  double resolution{0.025};              ///< m per cell side
  std::vector<double> min{-2.5, -4.2};   ///< m, world x, y of the grid's lower-left corner
  std::vector<double> max{2.5, 1.95};    ///< m, its upper-right corner
  int stride{2};                         ///< every stride-th pixel of every stride-th row is used
  double min_range{0.3};                 ///< m of depth: nearer points are the robot itself (its arm, a held jar)
  double max_range{3.5};                 ///< m of depth: farther points are too sparse and too noisy
  /// A cell's height in a frame is the min_points-th highest of the frame's
  /// points in it; a cell with fewer points is not seen by that frame.
  int min_points{2};
  double body_margin{0.05};              ///< m added to the footprint radius and to every link's shapes
  double load_radius{0.1};               ///< m about the grasp point: a jar in the gripper is the robot's too
  double publish_period{0.5};            ///< s of simulation time between publications (tiago_perception)
  /// m above the floor: higher points are left out, so that the map holds
  /// what stands where the arm works, not what hangs above it (a wall
  /// cabinet over a worktop would hide the worktop's back half).
  double ceiling{1.3};
  /// m added to a detected jar's radius, and to its top, for the column
  /// its points are left out in (tiago_perception: this frame's sighting
  /// and its track). No more than the scene's margin round a detected jar
  /// (manipulation.yaml's `margin`), so that nothing the arm could touch
  /// beside a jar is lost.
  double object_margin{0.03};

  template <class V> void visit(V& v) {
    v("resolution", resolution, config::Range{0.005, 1.0});
    v("min", min, config::Numbers{2});
    v("max", max, config::Numbers{2});
    v("stride", stride, config::Range{1, 64});
    v("min_range", min_range, config::AtLeast{0});
    v("max_range", max_range, config::GreaterThan{0});
    v("min_points", min_points, config::Range{1, 64});
    v("body_margin", body_margin, config::Range{0, 1});
    v("load_radius", load_radius, config::Range{0, 1});
    v("publish_period", publish_period, config::GreaterThan{0});
    v("ceiling", ceiling, config::GreaterThan{0});
    v("object_margin", object_margin, config::Range{0, 0.2});
  }
};

/// A solid part of the robot in the world (an arm link, the gripper), with
/// its margin already added: a box of half extents `half`, a cylinder along
/// its z of radius half.x() and half length half.z(), or a sphere of
/// radius half.x().
struct BodyPart {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind{Kind::kSphere};
  Eigen::Isometry3d part_in_world{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d half{0, 0, 0};  ///< m

  bool contains(const Eigen::Vector3d& world) const;
  /// The radius of a sphere about the part's centre that holds it, m.
  double bounding_radius() const;
};

/// The robot as the camera sees it; its points are left out of the map.
/// The base seen from above: points within `radius` of `centre` (world
/// x, y, m), at any height, are the robot's body or its tucked arm; an arm
/// reaching out beyond that is `parts`.
struct RobotBody {
  Eigen::Vector2d centre{0, 0};
  double radius{0};
  std::vector<BodyPart> parts;
};

/// A detected object as the arm's scene holds it: a vertical column of
/// `radius` round `centre` (world x, y, m) up to `top` (m). The points in it
/// are the object's, which needs no cells of its own: a jar's points, spread
/// by each frame's pose error (the gps's 1 cm, the compass's 5 mrad) to
/// cells past the scene's margin round it and kept there (a cell behind a
/// jar is never looked through), made the gripper "touch something the
/// camera saw" beside the jar it was to grasp, and stayed where a jar had
/// been carried from (level 2, seeds 9 and 13).
struct Column {
  Eigen::Vector2d centre{0, 0};
  double radius{0};
  double top{0};
};

/// What one frame did to the map.
struct FrameUpdate {
  int points{0};  ///< pixels that gave a point inside the grid, off the robot
  int cells{0};   ///< cells that this frame saw (min_points or more of its points in each)
};

class HeightMap {
 public:
  /// @throws std::invalid_argument if the bounds are empty, the resolution
  /// is not positive or min_range is not below max_range.
  explicit HeightMap(const HeightMapConfig& config);

  /// Folds one depth frame in. `depth`: camera.width x camera.height
  /// floats (precondition), m along the optical axis, row-major; 0, NaN and
  /// infinities are "no return". Every stride-th pixel is back-projected
  /// with `camera`; points with a depth outside [min_range, max_range],
  /// outside the grid, over the body's footprint or in one of its parts
  /// are dropped. Each cell that the frame saw gets the frame's height (the
  /// min_points-th highest of its points) if that is higher than what it
  /// held, or if the frame looked through the old top (the depth at the
  /// pixel of the cell's centre at its old height lies more than 2 cells'
  /// sides beyond it): so a jar picked up from a worktop disappears once
  /// the camera sees the worktop behind where it stood, while a frame that
  /// shows only the floor under a table's edge (the top out of the picture)
  /// leaves the table as it was. A drop of less than about 2 cells' sides
  /// seen from steeply above may stay. Cells the frame did not see keep
  /// their height. Points in one of `objects` are left out too.
  FrameUpdate integrate(const float* depth, const CameraModel& camera, const RobotBody& body,
                        const std::vector<Column>& objects = {});

  const grid::GridInfo& info() const { return info_; }
  const HeightMapConfig& config() const { return config_; }
  /// m above the floor, or nothing if unseen or outside the grid.
  std::optional<double> height(grid::Cell c) const;
  std::optional<double> height_at(const Eigen::Vector2d& world_xy) const { return height(info_.cell_of(world_xy)); }
  /// Every cell: m, NaN where unseen.
  const std::vector<float>& heights() const { return heights_; }

  /// As published on `height_map`: each cell's height in whole centimetres
  /// (rounded) clamped to 0..127, -1 where unseen.
  grid::OccupancyGrid centimetres() const;

 private:
  HeightMapConfig config_;
  grid::GridInfo info_;
  std::vector<float> heights_;
  std::vector<std::pair<int, float>> scratch_;  ///< this frame's (cell index, height) pairs
};

}  // namespace tiago::perception
