#pragma once
/// @file
/// Colour segmentation of an RGB image: the pixels of each object class
/// (a jar's colour, a cereal box's) by HSV thresholds from config, grouped
/// into connected blobs and filtered by size and shape. Knows nothing of
/// DDS; OpenCV stays inside the implementation.

#include "common/config.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace tiago::perception {

/// What one kind of object looks like, and how to place it in 3D.
struct ColourClass {
  std::string object_class{"jar"};  ///< "jar", "cereal_box"
  std::string label;                ///< "honey", "jam_red", ...
  /// OpenCV HSV bounds: hue 0..179 (the range wraps through 0 when the
  /// lower hue exceeds the upper), saturation and value 0..255.
  std::vector<double> hsv_min{0, 0, 0}, hsv_max{179, 255, 255};
  int min_pixels{40};        ///< smaller blobs are noise (or too far away)
  double min_fill{0.45};     ///< blob pixels / bounding box area
  double max_aspect{4.0};    ///< of the bounding box, long side / short side
  double radius{0.045};      ///< m from the visible surface to the object's vertical axis
  bool cylinder{true};       ///< fit the visible surface as a cylinder of `radius`
  /// m: half the object's longest side on the floor. What the camera sees
  /// of part of it (a box half hidden behind a jar) lies up to this far
  /// from its centre, and is still that object (Tracker's gate). 0: radius.
  double half_length{0};
  /// m, the object's height, when known: its centre is then placed this
  /// much below the top the camera sees, half of it. 0: at the middle
  /// height of what is visible, which from above (the top seen whole, the
  /// foot hidden behind a worktop's edge) was 2.4 cm over a jar's centre.
  double height{0};

  template <class V> void visit(V& v) {
    v("object_class", object_class);
    v("label", label);
    v("hsv_min", hsv_min, config::Numbers{3, 0, 255});
    v("hsv_max", hsv_max, config::Numbers{3, 0, 255});
    v("min_pixels", min_pixels, config::AtLeast{1});
    v("min_fill", min_fill, config::Range{0, 1});
    v("max_aspect", max_aspect, config::AtLeast{1});
    v("radius", radius, config::Range{0, 1});
    v("cylinder", cylinder);
    v("half_length", half_length, config::Range{0, 1});
    v("height", height, config::Range{0, 2});
  }
};

/// An RGB image, row-major, 3 bytes a pixel.
struct RgbView {
  int width{0}, height{0};
  const std::uint8_t* data{nullptr};
};

struct PixelBox {
  int x{0}, y{0}, width{0}, height{0};
};

struct Blob {
  std::size_t class_index{0};  ///< into the classes given to segment()
  PixelBox box;
  std::vector<int> pixels;     ///< row * width + column of each pixel
};

/// The blobs of every class, largest first within a class.
/// @throws std::invalid_argument for an image without pixels.
std::vector<Blob> segment(const RgbView& image, const std::vector<ColourClass>& classes);

}  // namespace tiago::perception
