#include "services/manipulation/motion_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tiago::manipulation {

namespace {

/// Centres along [-half, half] for spheres of radius r: one in the middle
/// if the extent fits in one, else rows spaced at most 0.7 r from face to face.
std::vector<double> centres_along(double half, double r) {
  if (half <= r + 1e-12) return {0.0};
  const double span = 2 * (half - r);
  const int n = static_cast<int>(std::ceil(span / (0.7 * r))) + 1;
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(-(half - r) + span * i / (n - 1));
  return out;
}

}  // namespace

std::vector<ArmSphere> decompose(const robot::Shape& shape, int link, double min_radius) {
  const Eigen::Isometry3d T = robot::from_xyz_rpy(shape.xyz, shape.rpy);
  std::vector<ArmSphere> out;
  auto add = [&](const Eigen::Vector3d& local, double r) { out.push_back({link, T * local, r}); };
  switch (shape.kind) {
    case robot::Shape::Kind::kSphere: add(Eigen::Vector3d::Zero(), shape.size[0]); break;
    case robot::Shape::Kind::kCylinder: {
      const double r = std::max(shape.size[0], min_radius);
      for (double z : centres_along(shape.size[2] / 2, r)) add({0, 0, z}, r);
      break;
    }
    case robot::Shape::Kind::kBox: {
      const double r = std::max(std::min({shape.size[0], shape.size[1], shape.size[2]}) / 2, min_radius);
      for (double x : centres_along(shape.size[0] / 2, r))
        for (double y : centres_along(shape.size[1] / 2, r))
          for (double z : centres_along(shape.size[2] / 2, r)) add({x, y, z}, r);
      break;
    }
  }
  return out;
}

ArmModel::ArmModel(const robot::Kinematics& kinematics, ArmModelConfig config)
    : kinematics_(kinematics), config_(std::move(config)) {
  const auto& d = kinematics_.description();
  for (const auto& name : config_.links) {
    const int link = kinematics_.link_index(name);
    if (link < 0) throw std::invalid_argument(fmt::format("arm model: no link '{}' in {}", name, d.file));
    for (const auto& j : d.joints)
      if (j.child == name)
        for (const auto& s : j.shapes)
          for (const auto& sphere : decompose(s, link, config_.min_radius)) spheres_.push_back(sphere);
  }
  const auto frame = std::find_if(d.frames.begin(), d.frames.end(),
                                  [&](const robot::Frame& f) { return f.name == config_.hold_frame; });
  if (frame == d.frames.end())
    throw std::invalid_argument(fmt::format("arm model: no frame '{}' in {}", config_.hold_frame, d.file));
  grasp_link_ = kinematics_.link_index(frame->parent);
  grasp_in_link_ = robot::from_xyz_rpy(frame->xyz, frame->rpy);
}

std::vector<ArmSphere> ArmModel::held_spheres(const HeldObject& held) const {
  robot::Shape s;
  s.kind = robot::Shape::Kind::kCylinder;
  s.size[0] = s.size[1] = held.radius;
  s.size[2] = held.height;
  std::vector<ArmSphere> out = decompose(s, grasp_link_, config_.min_radius);
  const Eigen::Isometry3d upright(Eigen::AngleAxisd(-held.grasp_pitch, Eigen::Vector3d::UnitY()));
  for (auto& sphere : out) sphere.centre = grasp_in_link_ * (upright * sphere.centre);
  return out;
}

std::string describe(const Collision& c) {
  return fmt::format("{} would touch {} at ({:.2f}, {:.2f}, {:.2f})", c.link, c.obstacle, c.point.x(), c.point.y(),
                     c.point.z());
}

ArmChecker::ArmChecker(const ArmModel& model, const ArmScene& scene, const BasePose& base,
                       std::optional<HeldObject> held)
    : model_(&model),
      scene_(&scene),
      base_(base),
      held_(held),
      base_in_world_(model.kinematics().base_link_in_world(base.x, base.y, base.yaw)) {
  if (held_) held_spheres_ = model.held_spheres(*held_);
}

ArmChecker ArmChecker::holding(std::optional<HeldObject> held) const {
  ArmChecker out(*model_, *scene_, base_, held);
  out.extra_ = extra_;
  return out;
}

ArmChecker ArmChecker::with_object(const SceneObject& object, double margin) const {
  ArmChecker out = *this;
  out.extra_.push_back({object, margin});
  return out;
}

std::optional<Collision> ArmChecker::check(const Eigen::VectorXd& q) const {
  if (scene_->empty() && extra_.empty()) return std::nullopt;
  const auto poses = model_->kinematics().link_poses(q);
  const auto& info = scene_->info();
  const double max_margin = scene_->max_margin();
  auto test = [&](const ArmSphere& s, bool held) -> std::optional<Collision> {
    const Eigen::Vector3d c = base_in_world_ * (poses[static_cast<std::size_t>(s.link)] * s.centre);
    const auto name = [&] {
      return held ? std::string("the held jar") : model_->kinematics().link_names()[static_cast<std::size_t>(s.link)];
    };
    for (const auto& [o, margin] : extra_) {
      const double d = std::max(0.0, (c.head<2>() - o.centre).norm() - o.radius);
      const double dz = std::max(0.0, c.z() - o.top);
      const double R = s.radius + margin;
      if (d * d + dz * dz < R * R)
        return Collision{name(), c, scene_->empty() ? grid::Cell{} : info.cell_of(c.head<2>()), o.name, o.top};
    }
    if (scene_->empty()) return std::nullopt;
    const double R_max = s.radius + max_margin;
    const double lowest = c.z() - R_max;
    // The cells of the grid within R_max in x and y, in rows; a block of
    // them whose reach (top and margin) the sphere clears is passed over whole.
    const auto a = info.cell_of(c.head<2>() - Eigen::Vector2d::Constant(R_max));
    const auto b = info.cell_of(c.head<2>() + Eigen::Vector2d::Constant(R_max));
    const int x0 = std::max(a.x, 0), x1 = std::min(b.x, info.width - 1);
    const int y0 = std::max(a.y, 0), y1 = std::min(b.y, info.height - 1);
    constexpr int B = ArmScene::kBlock;
    const double bottom = c.z() - s.radius;
    bool near = false;
    for (int by = y0 / B; by <= y1 / B && !near; ++by)
      for (int bx = x0 / B; bx <= x1 / B && !near; ++bx) near = scene_->block_reach(bx, by) > bottom;
    if (!near) return std::nullopt;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (scene_->block_reach(x / B, y / B) <= bottom) {
          x = (x / B + 1) * B - 1;  // the block's last cell; the loop steps past it
          continue;
        }
        const float top = scene_->top({x, y});
        if (top <= lowest) continue;
        // The distance from the sphere's centre to the column of the cell.
        const Eigen::Vector2d lo = info.origin + info.resolution * Eigen::Vector2d(x, y);
        const Eigen::Vector2d hi = lo + Eigen::Vector2d::Constant(info.resolution);
        const Eigen::Vector2d d = (lo - c.head<2>()).cwiseMax(c.head<2>() - hi).cwiseMax(0.0);
        const double dz = std::max(0.0, c.z() - top);
        const double R = s.radius + scene_->margin(scene_->kind({x, y}));
        if (d.squaredNorm() + dz * dz < R * R)
          return Collision{name(), c, {x, y}, scene_->what({x, y}), top};
      }
    return std::nullopt;
  };
  for (const auto& s : model_->spheres())
    if (auto hit = test(s, false)) return hit;
  for (const auto& s : held_spheres_)
    if (auto hit = test(s, true)) return hit;
  return std::nullopt;
}

MotionCheck ArmChecker::check_motion(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double max_step,
                                     bool include_start) const {
  if (a.size() != b.size()) throw std::invalid_argument("check_motion: configurations of different sizes");
  if (!(max_step > 0)) throw std::invalid_argument("check_motion: max_step must be positive");
  MotionCheck out;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / max_step)));
  for (int i = include_start ? 0 : 1; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const Eigen::VectorXd q = a + t * (b - a);
    ++out.configurations;
    if (auto hit = check(q)) {
      out.free = false;
      out.collision = hit;
      out.at = q;
      out.fraction = t;
      return out;
    }
  }
  return out;
}

}  // namespace tiago::manipulation
