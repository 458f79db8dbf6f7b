#pragma once
/// @file
/// A camera frame as a picture of what perception saw in it: each located
/// blob boxed and named. Written when a
/// track is new, so a run's folder shows each detection as the robot saw it.

#include "services/perception/colour_segmentation.hpp"
#include "services/perception/object_locator.hpp"

#include <filesystem>
#include <vector>

namespace tiago::perception {

/// Writes `frame` (rgb8) as a PNG with the boxes and labels of `seen`.
/// @throws std::runtime_error if the file cannot be written.
void write_snapshot(const std::filesystem::path& path, const RgbView& frame, const std::vector<Observation>& seen,
                    const std::vector<ColourClass>& classes);

}  // namespace tiago::perception
