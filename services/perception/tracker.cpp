#include "services/perception/tracker.hpp"

#include <algorithm>
#include <cmath>

namespace tiago::perception {

namespace {

// Objects stand on surfaces, and a sighting sits at the middle height of
// what is visible of it, which moves with the view (a box seen over the
// counter's edge, then whole): the gate is the distance on the floor.
double apart(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).head<2>().norm(); }

}  // namespace

std::vector<Track> Tracker::update(const std::vector<Observation>& seen, double t, const SeenEmpty& seen_empty) {
  std::vector<bool> taken(tracks_.size(), false);  // one sighting per track per image
  for (const auto& o : seen) {
    std::size_t best = tracks_.size();
    const double gate = gate_for(o.class_index);
    double best_d = gate;
    bool piece = false;  // of a track another sighting of this image joined
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (tracks_[i].class_index != o.class_index) continue;
      const double d = apart(tracks_[i].position, o.position);
      if (d >= gate) continue;
      if (taken[i]) {
        piece = true;
      } else if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    // An object cut in two by something in front of it (a jar before a
    // box) is two blobs of one label: the second is no new object.
    if (best == tracks_.size() && piece) continue;
    // A partial sighting (cut by the border, or by the arm, a jar in front,
    // the fingers round a jar being carried) is biased towards what is
    // seen of it: it may start a track, never move one.
    // Biased by up to its radius: within twice the gate it is of a track.
    const bool near_a_track = std::ranges::any_of(tracks_, [&](const Track& tr) {
      return tr.class_index == o.class_index && apart(tr.position, o.position) < 2 * gate;
    });
    if (o.partial && near_a_track) continue;
    if (best == tracks_.size()) {
      tracks_.push_back({next_id_++, o.class_index, o.position, o.sigma, o.box, 1, t});
      taken.push_back(true);
      continue;
    }
    auto& tr = tracks_[best];
    const double wa = 1 / (tr.sigma * tr.sigma), wb = 1 / (o.sigma * o.sigma);
    tr.position = (wa * tr.position + wb * o.position) / (wa + wb);
    // Never certain beyond the depth camera's own 2 mm: a nudged jar still moves its track.
    tr.sigma = std::max(0.002, 1 / std::sqrt(wa + wb));
    tr.box = o.box;
    ++tr.sightings;
    tr.last_seen = t;
    tr.misses = 0;
    taken[best] = true;
  }
  std::vector<Track> forgotten;
  if (!seen_empty) return forgotten;
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (!taken[i] && seen_empty(tracks_[i].position)) ++tracks_[i].misses;
  std::erase_if(tracks_, [&](const Track& tr) {
    if (tr.misses < forget_after_) return false;
    forgotten.push_back(tr);
    return true;
  });
  return forgotten;
}

}  // namespace tiago::perception
