#ifndef KINTRAJ_DETAIL_FIGURE_TEXT_HPP
#define KINTRAJ_DETAIL_FIGURE_TEXT_HPP

/// \file
/// Text on figures that is never cut off: each label is scaled down until its box fits the
/// room it has, and (for tests) logged with the canvas it was drawn on.  Shared by the
/// figures of opencv/ and learn/report.hpp (both already draw with OpenCV).

#include <algorithm>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace kintraj::detail {

/// A text drawn on a figure: its box (from cv::getTextSize, baseline included) and the size of
/// the canvas it was drawn on.
struct text_box {
  std::string text;
  cv::Rect box;
  cv::Size canvas;
  /// True when the whole box lies on the canvas.
  bool fits() const noexcept { return box.x >= 0 && box.y >= 0 && box.x + box.width <= canvas.width && box.y + box.height <= canvas.height; }
};

/// Where a figure logs its texts (nullptr: not logged).
using text_log = std::vector<text_box>;

/// Draws `text` with its baseline starting at `origin`, at `scale` or smaller: the scale shrinks
/// (down to 0.25) until the text is at most `max_width` pixels wide (<= 0: the room right of
/// origin.x), then the box is moved inside the canvas.  Logs the box drawn; returns it.
inline cv::Rect put_text_fitted(cv::Mat& img, const std::string& text, cv::Point origin, double scale, const cv::Scalar& colour,
                                text_log* log = nullptr, int max_width = 0, int font = cv::FONT_HERSHEY_SIMPLEX,
                                int thickness = 1) {
  const int room = max_width > 0 ? max_width : img.cols - origin.x;
  int baseline = 0;
  cv::Size sz = cv::getTextSize(text, font, scale, thickness, &baseline);
  while (sz.width > room && scale > 0.25) {
    scale *= 0.9;
    sz = cv::getTextSize(text, font, scale, thickness, &baseline);
  }
  origin.x = std::max(0, std::min(origin.x, img.cols - sz.width));
  origin.y = std::max(sz.height, std::min(origin.y, img.rows - baseline - 1));
  cv::putText(img, text, origin, font, scale, colour, thickness, cv::LINE_AA);
  const cv::Rect box(origin.x, origin.y - sz.height, sz.width, sz.height + baseline);
  if (log) log->push_back({text, box, img.size()});
  return box;
}

}  // namespace kintraj::detail

#endif  // KINTRAJ_DETAIL_FIGURE_TEXT_HPP
