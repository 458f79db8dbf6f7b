#include "common/dds/pose_source.hpp"

#include "common/dds/qos.hpp"
#include "common/dds/sim_clock.hpp"

#include <cmath>

namespace tiago::dds {

namespace {

constexpr std::size_t kKept = 100;    ///< estimates: a second at the 10 ms control period
constexpr std::size_t kWait = 5;      ///< later ticks after which a tick's missing sample is lost

}  // namespace

PoseSource::PoseSource(Node& node, const robot::RobotDescription& robot) : filter_(robot.base, robot.localisation) {
  odom_sub_ = node.subscribe<nav_msgs::msg::Odometry>("odom", Qos::sensor(), [this](const auto& m) {
    const auto& p = m.pose().pose();
    const robot::PlanarPose wheels{p.position().x(), p.position().y(),
                                   2 * std::atan2(p.orientation().z(), p.orientation().w())};
    offer(from_msg(m.header().stamp()), [&](Sample& s) {
      s.odometry = wheels;
      s.linear = m.twist().twist().linear().x();
      s.angular = m.twist().twist().angular().z();
    });
  });
  gps_sub_ = node.subscribe<geometry_msgs::msg::PointStamped>("gps", Qos::sensor(), [this](const auto& m) {
    offer(from_msg(m.header().stamp()), [&](Sample& s) {
      s.x = m.point().x();
      s.y = m.point().y();
    });
  });
  compass_sub_ = node.subscribe<tiago_msgs::msg::Compass>("compass", Qos::sensor(), [this](const auto& m) {
    offer(from_msg(m.header().stamp()), [&](Sample& s) { s.yaw = m.yaw(); });
  });
}

PoseSource::~PoseSource() {
  // The subscriptions first: no callback may run on what goes after them.
  odom_sub_.reset();
  gps_sub_.reset();
  compass_sub_.reset();
}

template <class Fill> void PoseSource::offer(Nanos stamp, Fill&& fill) {
  std::lock_guard lock(mutex_);
  if (!estimates_.empty() && stamp <= estimates_.back().stamp) return;  // its tick was given up
  fill(pending_[stamp]);
  // Tick by tick, in order: a tick whose samples are not all here yet holds
  // the later ones back, until so many later ticks came that one of its
  // samples must be lost; the odometry of the next carries its move.
  while (!pending_.empty()) {
    const auto& [t, s] = *pending_.begin();
    if (s.odometry && s.x && s.y && s.yaw) {
      estimates_.push_back({t, filter_.step(*s.odometry, *s.x, *s.y, *s.yaw), s.linear, s.angular});
      if (estimates_.size() > kKept) estimates_.pop_front();
    } else if (pending_.size() <= kWait) {
      return;
    }
    pending_.erase(pending_.begin());
  }
}

std::optional<StampedPose> PoseSource::latest() const {
  std::lock_guard lock(mutex_);
  if (estimates_.empty()) return std::nullopt;
  return estimates_.back();
}

std::optional<robot::PlanarPose> PoseSource::at(Nanos stamp) const {
  std::lock_guard lock(mutex_);
  for (auto it = estimates_.rbegin(); it != estimates_.rend(); ++it)
    if (it->stamp == stamp) return it->pose;
  return std::nullopt;
}

std::optional<StampedPose> PoseSource::as_of(Nanos t) const {
  std::lock_guard lock(mutex_);
  for (auto it = estimates_.rbegin(); it != estimates_.rend(); ++it)
    if (it->stamp <= t) return *it;
  return std::nullopt;
}

bool PoseSource::matched() const { return odom_sub_->matched() > 0 && gps_sub_->matched() > 0 && compass_sub_->matched() > 0; }

}  // namespace tiago::dds
