#pragma once
/// @file
/// Between the topic types and the project's plain types: headers, grids
/// (nav_msgs/OccupancyGrid <-> tiago::grid::OccupancyGrid) and paths
/// (nav_msgs/Path <-> world waypoints). Frames are the world's ("world").

#include "common/clock.hpp"
#include "common/dds/types.hpp"
#include "common/grid/grid.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace tiago::dds {

std_msgs::msg::Header header(Nanos stamp, const std::string& frame);

nav_msgs::msg::OccupancyGrid to_msg(const grid::OccupancyGrid& g, Nanos stamp, const std::string& frame = "world");

/// @throws std::invalid_argument if the grid is rotated, its size does not
/// match its data, or its resolution is not positive.
grid::OccupancyGrid from_msg(const nav_msgs::msg::OccupancyGrid& m);

/// A path of poses in the plane; each pose faces the next waypoint.
nav_msgs::msg::Path to_path(const std::vector<Eigen::Vector2d>& waypoints, Nanos stamp,
                            const std::string& frame = "world");
std::vector<Eigen::Vector2d> from_path(const nav_msgs::msg::Path& path);

/// Yaw (rad) of a quaternion that turns about z, and back.
double yaw_of(const geometry_msgs::msg::Quaternion& q);
geometry_msgs::msg::Quaternion quaternion_of_yaw(double yaw);

}  // namespace tiago::dds
