#include "learned/matching/lk_refine.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <opencv2/video/tracking.hpp>

#include "geometry/util/options.h"
#include "geometry/util/spec_params.h"
#include "learned/image/image_convert.h"

namespace twoview {
namespace {

const OptionTable<LkRefineOptions>& Table() {
  using O = LkRefineOptions;
  static const auto t =
      OptionTable<O>()
          .Add("window", &O::window, "LK window side (pixels)", AtLeast(3))
          .Add("levels", &O::levels, "pyramid levels", AtLeast(0))
          .Add("round_trip", &O::round_trip,
               "largest LK round-trip error kept (pixels), 0 = no check", NonNegative())
          .Add("max_shift", &O::max_shift, "largest move from the flow kept (pixels), 0 = any",
               NonNegative());
  return t;
}

std::vector<cv::Point2f> ToPoints(const Vec2List& v) {
  std::vector<cv::Point2f> out(v.size());
  for (size_t i = 0; i < v.size(); ++i)
    out[i] = cv::Point2f(static_cast<float>(v[i].x()), static_cast<float>(v[i].y()));
  return out;
}

}  // namespace

bool ParseLkRefineSpec(const std::string& spec, const std::string& what, LkRefineOptions* options) {
  const SpecParams p = ParseSpecParams(spec, what);
  if (p.name == "none" && p.values.empty()) return false;
  if (p.name != "lk")
    throw std::invalid_argument(
        what + ": must be none or lk[:window=W,levels=L,round_trip=T], got '" + spec + "'");
  *options = SpecOptions(Table(), p, what);
  return true;
}

void RefineMatchesLk(const cv::Mat& image0, const cv::Mat& image1, const LkRefineOptions& o,
                     Correspondences* m) {
  if (m->empty()) return;
  const cv::Mat g0 = ToGray8(image0), g1 = ToGray8(image1);
  const std::vector<cv::Point2f> p0 = ToPoints(m->x0);
  std::vector<cv::Point2f> p1 = ToPoints(m->x1), back = p0;
  std::vector<uchar> ok1, ok2;
  std::vector<float> err;
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  const cv::Size win(o.window, o.window);
  // Pyramids built once for both directions (each call would build both again).
  std::vector<cv::Mat> pyr0, pyr1;
  const int levels0 = cv::buildOpticalFlowPyramid(g0, pyr0, win, o.levels);
  const int levels1 = cv::buildOpticalFlowPyramid(g1, pyr1, win, o.levels);
  const int levels = std::min(levels0, levels1);
  cv::calcOpticalFlowPyrLK(pyr0, pyr1, p0, p1, ok1, err, win, levels, stop,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  if (o.round_trip > 0)
    cv::calcOpticalFlowPyrLK(pyr1, pyr0, p1, back, ok2, err, win, levels, stop,
                             cv::OPTFLOW_USE_INITIAL_FLOW);
  Correspondences out;
  const bool conf = m->confidence.size() == m->size();
  for (size_t i = 0; i < p0.size(); ++i) {
    if (!ok1[i]) continue;
    if (o.round_trip > 0 && (!ok2[i] || cv::norm(back[i] - p0[i]) > o.round_trip)) continue;
    if (o.max_shift > 0 && (Eigen::Vector2d(p1[i].x, p1[i].y) - m->x1[i]).norm() > o.max_shift)
      continue;
    if (p1[i].x < 0 || p1[i].y < 0 || p1[i].x > g1.cols - 1 || p1[i].y > g1.rows - 1) continue;
    out.x0.push_back(m->x0[i]);
    out.x1.emplace_back(p1[i].x, p1[i].y);
    if (conf) out.confidence.push_back(m->confidence[i]);
  }
  *m = std::move(out);
}

}  // namespace twoview
