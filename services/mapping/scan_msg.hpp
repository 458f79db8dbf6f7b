#pragma once
/// @file
/// sensor_msgs/LaserScan as the mapping library's Scan, for the DDS
/// adapters that feed it (tiago_mapping, tiago_navigation's guard).

#include "common/dds/types.hpp"
#include "services/mapping/occupancy_mapper.hpp"

namespace tiago::mapping {

inline Scan to_scan(const sensor_msgs::msg::LaserScan& m) {
  Scan s;
  s.angle_min = m.angle_min();
  s.angle_increment = m.angle_increment();
  s.range_min = m.range_min();
  s.range_max = m.range_max();
  s.ranges = m.ranges();
  return s;
}

}  // namespace tiago::mapping
