#include "services/perception/colour_segmentation.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

namespace tiago::perception {

namespace {

cv::Mat class_mask(const cv::Mat& hsv, const ColourClass& c) {
  const auto& lo = c.hsv_min;
  const auto& hi = c.hsv_max;
  cv::Mat mask;
  if (lo[0] <= hi[0]) {
    cv::inRange(hsv, cv::Scalar(lo[0], lo[1], lo[2]), cv::Scalar(hi[0], hi[1], hi[2]), mask);
  } else {  // red: the hue range wraps through 0
    cv::Mat a, b;
    cv::inRange(hsv, cv::Scalar(lo[0], lo[1], lo[2]), cv::Scalar(179, hi[1], hi[2]), a);
    cv::inRange(hsv, cv::Scalar(0, lo[1], lo[2]), cv::Scalar(hi[0], hi[1], hi[2]), b);
    mask = a | b;
  }
  // Single stray pixels (edges blending two colours) are not objects.
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  return mask;
}

}  // namespace

std::vector<Blob> segment(const RgbView& image, const std::vector<ColourClass>& classes) {
  if (image.width <= 0 || image.height <= 0 || !image.data)
    throw std::invalid_argument("segment: the image has no pixels");
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data));
  cv::Mat hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
  std::vector<Blob> out;
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const auto& c = classes[k];
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(class_mask(hsv, c), labels, stats, centroids, 8, CV_32S);
    std::vector<Blob> found;
    for (int i = 1; i < n; ++i) {  // 0 is the background
      const int area = stats.at<int>(i, cv::CC_STAT_AREA);
      const PixelBox box{stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                         stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)};
      const double fill = static_cast<double>(area) / (box.width * box.height);
      const double aspect = static_cast<double>(std::max(box.width, box.height)) / std::min(box.width, box.height);
      if (area < c.min_pixels || fill < c.min_fill || aspect > c.max_aspect) continue;
      Blob b{k, box, {}};
      b.pixels.reserve(static_cast<std::size_t>(area));
      for (int y = box.y; y < box.y + box.height; ++y)
        for (int x = box.x; x < box.x + box.width; ++x)
          if (labels.at<int>(y, x) == i) b.pixels.push_back(y * image.width + x);
      found.push_back(std::move(b));
    }
    std::sort(found.begin(), found.end(), [](const Blob& a, const Blob& b) { return a.pixels.size() > b.pixels.size(); });
    for (auto& b : found) out.push_back(std::move(b));
  }
  return out;
}

}  // namespace tiago::perception
