#pragma once
/// @file
/// Fuses repeated sightings into tracks, so that a jar seen twice is one
/// jar: a sighting joins the nearest track of its label within the gate
/// and the track's position becomes the inverse-variance weighted mean.
/// Knows nothing of DDS.

#include "services/perception/object_locator.hpp"

#include <cstdint>
#include <vector>

namespace tiago::perception {

struct Track {
  std::uint32_t id{0};
  std::size_t class_index{0};
  Eigen::Vector3d position{0, 0, 0};
  double sigma{0};
  PixelBox box;                 ///< in the newest image that saw it
  std::uint32_t sightings{0};
  double last_seen{0};          ///< s
};

class Tracker {
 public:
  /// `gate`: m within which a sighting is of the same object.
  explicit Tracker(double gate = 0.08) : gate_(gate) {}
  /// Folds in one image's sightings, taken at time `t` (s).
  void update(const std::vector<Observation>& seen, double t);
  const std::vector<Track>& tracks() const { return tracks_; }
  /// Forgets every track (a world that changed, say).
  void clear() { tracks_.clear(); }

 private:
  double gate_;
  std::uint32_t next_id_{1};
  std::vector<Track> tracks_;
};

}  // namespace tiago::perception
