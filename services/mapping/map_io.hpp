#pragma once
/// @file
/// Occupancy grids on disk in the ROS map_server format: a greyscale PGM
/// image and a YAML file describing it, so that a map built once can be
/// reused and opened by other tools (ROS 1 map_server, Nav2 map_server,
/// GIMP). Knows nothing of DDS.
///
/// The YAML keys are those of map_server: image (path of the PGM, relative
/// to the YAML's directory unless absolute), resolution (m per cell),
/// origin [x, y, yaw] (m, m, rad: the lower-left corner of cell (0, 0)),
/// negate (0 or 1), occupied_thresh, free_thresh (occupancy probabilities,
/// 0..1) and the optional mode (trinary, the default, scale or raw). Row 0
/// of the image is the top of the map (highest y), so image rows run
/// opposite to grid rows.

#include "common/grid/grid.hpp"

#include <filesystem>

namespace tiago::mapping {

/// Where grid values are cut into black, grey and white when a map is saved.
struct MapFileThresholds {
  double occupied_thresh{0.65};  ///< occupancy (0..1) from which a cell is written black (occupied)
  double free_thresh{0.25};      ///< occupancy (0..1) up to which a cell is written white (free)
};

/// Writes `yaml_path` and its sibling image (the same path with extension
/// .pgm) in map_server's trinary form, as map_saver does: a cell of -1 is
/// written grey (205), a value >= occupied_thresh * 100 black (0), a value
/// in 0 .. free_thresh * 100 white (254) and anything in between grey. The
/// YAML names the image by its file name only, so the pair can be moved.
///
/// The thresholds in the YAML are the ones map_server reads the image with.
/// They are `t`'s, except that free_thresh is written as at most 0.196
/// (ROS 1 map_saver's value) and occupied_thresh in [0.2, 0.99]: the grey
/// 205 is an occupancy of 50/255 = 0.196.., so a larger free_thresh (such
/// as Nav2's default 0.25) would make every reader, this one included, load
/// unknown cells as free.
///
/// Each file is written to a temporary file in the same directory, flushed
/// to disk and renamed over the target, the PGM first: a crash leaves the
/// old pair, the new pair or the new PGM with the old YAML, never a
/// truncated file.
/// @throws std::invalid_argument if the grid's data does not match its info,
/// the grid is empty, its resolution or origin is not finite and positive
/// (resp. finite), the thresholds are not 0 <= free < occupied <= 1, or
/// `yaml_path` ends in .pgm.
/// @throws std::runtime_error naming the path on any I/O failure; the
/// temporary file is removed.
void save_map(const grid::OccupancyGrid& map, const std::filesystem::path& yaml_path,
              const MapFileThresholds& t = {});

/// Reads a map_server YAML and its image: a binary (P5) or ASCII (P2) PGM
/// with maxval 255. With p the pixel (255 - pixel if negate is 1) and
/// occ = (255 - p) / 255, a cell is 100 if occ > occupied_thresh, 0 if
/// occ < free_thresh and otherwise -1 (trinary) or
/// round(99 * (occ - free_thresh) / (occupied_thresh - free_thresh))
/// (scale). In raw mode the cell is p itself when p is 0..100, else -1.
/// Keys other than map_server's are ignored, as map_server does.
/// @throws tiago::config::ConfigError naming the file and the key if the
/// YAML cannot be read, a key is missing or of the wrong type, the
/// resolution is not positive, the origin's yaw is not 0 (rotated maps are
/// not supported) or the thresholds are not 0 <= free < occupied <= 1.
/// @throws std::runtime_error naming the image file if it cannot be read,
/// is not an 8-bit PGM or is truncated.
grid::OccupancyGrid load_map(const std::filesystem::path& yaml_path);

}  // namespace tiago::mapping
