#include "services/perception/snapshot.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace tiago::perception {

void write_snapshot(const std::filesystem::path& path, const RgbView& frame, const std::vector<Observation>& seen,
                    const std::vector<ColourClass>& classes) {
  cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<std::uint8_t*>(frame.data));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  // Twice the camera's size, so that the labels can be read.
  cv::resize(bgr, bgr, {}, 2.0, 2.0, cv::INTER_NEAREST);
  for (const auto& o : seen) {
    const cv::Rect box(2 * o.box.x, 2 * o.box.y, 2 * o.box.width, 2 * o.box.height);
    cv::rectangle(bgr, box, {255, 255, 255}, 2);
    const auto& text = classes.at(o.class_index).label;
    const cv::Point at(box.x, box.y > 14 ? box.y - 4 : box.y + box.height + 14);
    cv::putText(bgr, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 3);
    cv::putText(bgr, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.4, {255, 255, 255}, 1);
  }
  if (!cv::imwrite(path.string(), bgr)) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace tiago::perception
