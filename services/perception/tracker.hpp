#pragma once
/// @file
/// Fuses repeated sightings into tracks, so that a jar seen twice is one
/// jar: a sighting joins the nearest track of its label within the gate
/// (a distance on the floor: what is seen of an object sets its height),
/// and the track's position becomes the inverse-variance weighted mean; a
/// second sighting of one image within the gate of a track another joined
/// is a piece of the same object (cut in two by something in front).
/// A partial sighting (Observation::partial) may start a track but never
/// joins one. A track whose place the camera sees through, image after
/// image, with nothing of its label there, is forgotten: a jar carried
/// away leaves no ghost where it stood. Knows nothing of DDS.

#include "services/perception/object_locator.hpp"

#include <cstdint>
#include <algorithm>
#include <functional>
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
  int misses{0};                ///< images running that saw through its place
};

/// Whether an image saw through a point (world, m): nothing stands there.
using SeenEmpty = std::function<bool(const Eigen::Vector3d&)>;

class Tracker {
 public:
  /// `gate`: m within which a sighting is of the same object, or the
  /// class's own in `class_gates` (by class index) where it is larger (a
  /// box, seen in part, moves by up to half its length); a track is
  /// forgotten after `forget_after` images running saw through its place.
  explicit Tracker(double gate = 0.08, int forget_after = 3, std::vector<double> class_gates = {})
      : gate_(gate), forget_after_(forget_after), class_gates_(std::move(class_gates)) {}
  /// Folds in one image's sightings, taken at time `t` (s). A track no
  /// sighting joined counts a miss where `seen_empty` says the image saw
  /// through its position, and keeps its count where the image says
  /// nothing of it (out of view, hidden behind something nearer). Returns
  /// the tracks it forgot.
  std::vector<Track> update(const std::vector<Observation>& seen, double t, const SeenEmpty& seen_empty = {});
  const std::vector<Track>& tracks() const { return tracks_; }
  /// Forgets every track (a world that changed, say).
  void clear() { tracks_.clear(); }

 private:
  double gate_for(std::size_t class_index) const {
    return class_index < class_gates_.size() ? std::max(gate_, class_gates_[class_index]) : gate_;
  }
  double gate_;
  int forget_after_;
  std::vector<double> class_gates_;
  std::uint32_t next_id_{1};
  std::vector<Track> tracks_;
};

}  // namespace tiago::perception
