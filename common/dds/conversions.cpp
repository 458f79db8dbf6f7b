#include "common/dds/conversions.hpp"

#include "common/dds/sim_clock.hpp"

#include <cmath>
#include <stdexcept>

namespace tiago::dds {

std_msgs::msg::Header header(Nanos stamp, const std::string& frame) {
  std_msgs::msg::Header h;
  h.stamp(to_msg(stamp));
  h.frame_id(frame);
  return h;
}

double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z()));
}

geometry_msgs::msg::Quaternion quaternion_of_yaw(double yaw) {
  geometry_msgs::msg::Quaternion q;
  q.x(0);
  q.y(0);
  q.z(std::sin(yaw / 2));
  q.w(std::cos(yaw / 2));
  return q;
}

nav_msgs::msg::OccupancyGrid to_msg(const grid::OccupancyGrid& g, Nanos stamp, const std::string& frame) {
  nav_msgs::msg::OccupancyGrid m;
  m.header(header(stamp, frame));
  m.info().map_load_time(to_msg(stamp));
  m.info().resolution(static_cast<float>(g.info.resolution));
  m.info().width(static_cast<std::uint32_t>(g.info.width));
  m.info().height(static_cast<std::uint32_t>(g.info.height));
  m.info().origin().position().x(g.info.origin.x());
  m.info().origin().position().y(g.info.origin.y());
  m.info().origin().orientation(quaternion_of_yaw(0));
  m.data().assign(g.data.begin(), g.data.end());
  return m;
}

grid::OccupancyGrid from_msg(const nav_msgs::msg::OccupancyGrid& m) {
  const auto& info = m.info();
  if (std::abs(yaw_of(info.origin().orientation())) > 1e-6)
    throw std::invalid_argument("occupancy grid: rotated grids are not supported");
  if (!(info.resolution() > 0)) throw std::invalid_argument("occupancy grid: resolution is not positive");
  if (m.data().size() != static_cast<std::size_t>(info.width()) * info.height())
    throw std::invalid_argument("occupancy grid: data size does not match width x height");
  grid::OccupancyGrid g;
  // The message carries the resolution as a float: 0.025 comes back as
  // 0.0250000004. Rounding to a nanometre gives the sender's double back.
  g.info.resolution = std::round(static_cast<double>(info.resolution()) * 1e9) / 1e9;
  g.info.origin = {info.origin().position().x(), info.origin().position().y()};
  g.info.width = static_cast<int>(info.width());
  g.info.height = static_cast<int>(info.height());
  g.data.assign(m.data().begin(), m.data().end());
  return g;
}

nav_msgs::msg::Path to_path(const std::vector<Eigen::Vector2d>& waypoints, Nanos stamp, const std::string& frame) {
  nav_msgs::msg::Path p;
  p.header(header(stamp, frame));
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    geometry_msgs::msg::PoseStamped ps;
    ps.header(header(stamp, frame));
    ps.pose().position().x(waypoints[i].x());
    ps.pose().position().y(waypoints[i].y());
    const Eigen::Vector2d d = i + 1 < waypoints.size() ? waypoints[i + 1] - waypoints[i]
                              : i > 0                  ? waypoints[i] - waypoints[i - 1]
                                                       : Eigen::Vector2d(1, 0);
    ps.pose().orientation(quaternion_of_yaw(std::atan2(d.y(), d.x())));
    p.poses().push_back(ps);
  }
  return p;
}

std::vector<Eigen::Vector2d> from_path(const nav_msgs::msg::Path& path) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(path.poses().size());
  for (const auto& ps : path.poses()) out.emplace_back(ps.pose().position().x(), ps.pose().position().y());
  return out;
}

}  // namespace tiago::dds
