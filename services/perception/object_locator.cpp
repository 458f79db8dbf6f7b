#include "services/perception/object_locator.hpp"

#include <algorithm>
#include <cmath>

namespace tiago::perception {

Eigen::Vector3d CameraModel::point(double u, double v, double depth) const {
  // Image right is the camera's -y, image down its -z.
  return camera_in_world * Eigen::Vector3d(depth, -(u - cx) * depth / fx, -(v - cy) * depth / fy);
}

std::optional<Eigen::Vector3d> CameraModel::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d p = camera_in_world.inverse() * world;
  if (p.x() <= 1e-6) return std::nullopt;
  return Eigen::Vector3d(cx - fx * p.y() / p.x(), cy - fy * p.z() / p.x(), p.x());
}

bool sees_through(const float* depth, const CameraModel& camera, const Eigen::Vector3d& world, double beyond,
                  int border) {
  const auto uvd = camera.project(world);
  if (!uvd || uvd->z() < camera.depth_min || uvd->z() > camera.depth_max) return false;
  const int u = static_cast<int>(std::lround(uvd->x())), v = static_cast<int>(std::lround(uvd->y()));
  const int b = std::max(border, 1);
  if (u < b || v < b || u >= camera.width - b || v >= camera.height - b) return false;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const float d = depth[(v + dv) * camera.width + (u + du)];
      if (!std::isfinite(d) || d <= uvd->z() + beyond) return false;
    }
  return true;
}

CameraModel pinhole(int width, int height, double hfov) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = (width / 2.0) / std::tan(hfov / 2);
  // Pixel centres: column u covers [u, u + 1), its centre is u + 0.5.
  c.cx = width / 2.0 - 0.5;
  c.cy = height / 2.0 - 0.5;
  return c;
}

namespace {

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// The height of an object's top: the median of the points within 1 cm of
/// the highest one (a lid seen from above is flat; depth noise spreads it).
double top(const std::vector<double>& zs) {
  const double highest = *std::max_element(zs.begin(), zs.end());
  std::vector<double> band;
  for (double z : zs)
    if (z >= highest - 0.01) band.push_back(z);
  return median(band);
}

/// The centre of the circle of radius r that best fits the points (least
/// squares on the distance to it), from `start`: Gauss-Newton.
Eigen::Vector2d fit_circle(const std::vector<Eigen::Vector2d>& pts, double r, Eigen::Vector2d c) {
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix2d JtJ = Eigen::Matrix2d::Zero();
    Eigen::Vector2d Jtr = Eigen::Vector2d::Zero();
    for (const auto& p : pts) {
      const Eigen::Vector2d d = c - p;
      const double n = d.norm();
      if (n < 1e-9) continue;
      const Eigen::Vector2d j = d / n;  // d(|c - p| - r)/dc
      JtJ += j * j.transpose();
      Jtr += j * (n - r);
    }
    const Eigen::Vector2d step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) break;
    c += step;
    if (step.norm() < 1e-6) break;
  }
  return c;
}

}  // namespace

Cuts cuts(const Blob& blob, const float* depth, const CameraModel& camera) {
  Cuts out;
  const auto& b = blob.box;
  out.border = b.x <= 0 || b.y <= 0 || b.x + b.width >= camera.width || b.y + b.height >= camera.height;
  if (out.border) return out;
  std::vector<char> in(static_cast<std::size_t>(b.width * b.height), 0);
  auto local = [&](int u, int v) { return static_cast<std::size_t>((v - b.y) * b.width + (u - b.x)); };
  for (int i : blob.pixels) in[local(i % camera.width, i / camera.width)] = 1;
  constexpr int kSides[3][2] = {{-1, 0}, {1, 0}, {0, -1}};
  for (int i : blob.pixels) {
    const int u = i % camera.width, v = i / camera.width;
    const float d = depth[i];
    if (!std::isfinite(d)) continue;
    for (const auto& s : kSides) {
      const int nu = u + s[0], nv = v + s[1];
      const bool inside = nu >= b.x && nu < b.x + b.width && nv >= b.y && nv < b.y + b.height;
      if (inside && in[local(nu, nv)]) continue;
      const float n = depth[nv * camera.width + nu];
      if (!std::isfinite(n) || n >= d - kOccluderStep) continue;
      (s[1] < 0 ? out.above : out.side) = true;
      if (out.above && out.side) return out;
    }
  }
  return out;
}

bool spans_width(const std::vector<Eigen::Vector2d>& seen, const Eigen::Vector2d& axis, const Eigen::Vector2d& eye,
                 double r, double slack) {
  const Eigen::Vector2d to = axis - eye;
  const double range = to.norm();
  if (seen.empty() || range <= r) return false;
  const Eigen::Vector2d across(-to.y() / range, to.x() / range);
  double lo = 0, hi = 0;
  for (const auto& p : seen) {
    const double a = (p - axis).dot(across);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  // The tangent points of the silhouette lie r sqrt(1 - r^2 / range^2) either side of the axis.
  const double half = r * std::sqrt(1 - r * r / (range * range));
  return hi - lo >= 2 * half - slack;
}

std::optional<Observation> locate(const Blob& blob, const ColourClass& cls, const float* depth,
                                  const CameraModel& camera) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(blob.pixels.size());
  for (int i : blob.pixels) {
    const double d = depth[i];
    if (!std::isfinite(d) || d < camera.depth_min || d > camera.depth_max) continue;
    pts.push_back(camera.point(i % camera.width, i / camera.width, d));
  }
  if (pts.size() < 10) return std::nullopt;
  std::vector<double> xs, ys, zs;
  for (const auto& p : pts) {
    xs.push_back(p.x());
    ys.push_back(p.y());
    zs.push_back(p.z());
  }
  // The visible surface's middle, pushed back from the camera by the
  // radius: the axis, roughly; a cylinder's fit then refines it.
  const Eigen::Vector2d cam = camera.camera_in_world.translation().head<2>();
  const Eigen::Vector2d surface(median(xs), median(ys));
  const Eigen::Vector2d away = (surface - cam).normalized();
  Eigen::Vector2d axis = surface + cls.radius * away;
  std::vector<Eigen::Vector2d> flat;
  for (const auto& p : pts) flat.push_back(p.head<2>());
  if (cls.cylinder) axis = fit_circle(flat, cls.radius, axis);
  double ss = 0;
  for (const auto& p : flat) {
    const double e = cls.cylinder ? (p - axis).norm() - cls.radius : (p - surface).dot(away);
    ss += e * e;
  }
  const double rms = std::sqrt(ss / static_cast<double>(flat.size()));
  Observation o;
  o.class_index = blob.class_index;
  o.position = {axis.x(), axis.y(), cls.height > 0 ? top(zs) - cls.height / 2 : median(zs)};
  // The fit's spread over its samples, and depth's own ~0.2 % of range.
  const double range = (surface - cam).norm();
  o.sigma = std::hypot(rms / std::sqrt(static_cast<double>(flat.size())) + 0.002, 0.002 * range);
  // Something nearer beside a jar hid none of it when what is seen spans
  // its width, less two pixels at its range: the 102 jar sightings nothing
  // was beside in a level-2 run fell at most 1.7 px short (the edges'
  // shading, the depth of grazing pixels).
  const Cuts cut = cuts(blob, depth, camera);
  const bool whole_width = cls.cylinder && spans_width(flat, axis, cam, cls.radius, 2 * range / camera.fx);
  o.partial = cut.border || cut.above || (cut.side && !whole_width);
  if (o.partial) o.sigma = std::max(o.sigma, kPartialSigma);
  o.box = blob.box;
  o.pixels = static_cast<int>(pts.size());
  return o;
}

}  // namespace tiago::perception
