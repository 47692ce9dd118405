#include "learned/flow/flow_picture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "learned/flow/flow_metrics.h"

namespace twoview {

double FlowSaturation(const cv::Mat& flow, double max_flow) {
  if (max_flow > 0) return max_flow;
  double largest = 0;
  for (int y = 0; y < flow.rows; ++y)
    for (int x = 0; x < flow.cols; ++x) {
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      if (std::isfinite(f[0]) && std::isfinite(f[1]))
        largest = std::max(largest, double(std::hypot(f[0], f[1])));
    }
  return largest > 0 ? largest : 1.0;
}

cv::Mat FlowPictureWithLegend(const cv::Mat& flow, double saturation) {
  cv::Mat picture = FlowToColor(flow, saturation);
  // The wheel is the colour coding of a disc whose flow points away from its centre, reaching
  // `saturation` at the rim; so a colour in the picture reads off as direction and magnitude.
  const int r = std::max(8, std::min(picture.cols, picture.rows) / 10);
  if (picture.cols < 2 * r + 8 || picture.rows < 2 * r + 24) return picture;
  cv::Mat disc(2 * r + 1, 2 * r + 1, CV_32FC2, cv::Scalar(NAN, NAN));
  for (int y = 0; y < disc.rows; ++y)
    for (int x = 0; x < disc.cols; ++x) {
      const double dx = x - r, dy = y - r;
      if (dx * dx + dy * dy <= r * r)
        disc.at<cv::Vec2f>(y, x) =
            cv::Vec2f(float(dx / r * saturation), float(dy / r * saturation));
    }
  const cv::Mat wheel = FlowToColor(disc, saturation);
  const cv::Rect box(4, 4, wheel.cols, wheel.rows);
  cv::Mat inside(disc.size(), CV_8U);
  for (int y = 0; y < disc.rows; ++y)
    for (int x = 0; x < disc.cols; ++x)
      inside.at<uchar>(y, x) = std::isfinite(disc.at<cv::Vec2f>(y, x)[0]) ? 255 : 0;
  wheel.copyTo(picture(box), inside);
  cv::circle(picture, cv::Point(4 + r, 4 + r), r, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  char text[64];
  std::snprintf(text, sizeof(text), "max %.3g px", saturation);
  const double font = std::max(0.35, r / 60.0);
  const cv::Point at(4, 2 * r + 20);
  cv::putText(picture, text, at, cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(picture, text, at, cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return picture;
}

}  // namespace twoview
