// twoview.viz: the pictures of the command line as arrays (the flow's colour coding with its
// wheel legend, as `twoview flow` writes it; the depth preview with its scale bar, as
// `twoview depth` writes depth.png) and a picture of a pose's matches. All 8-bit BGR (OpenCV's
// order: cv2.imwrite writes them as they are).
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "bindings.h"
#include "experiments/pipelines/depth_outputs.h"
#include "geometry/util/even_subset.h"
#include "learned/flow/flow_metrics.h"
#include "learned/flow/flow_picture.h"

namespace twoview::python {
namespace {

py::object FlowToColorFn(const py::object& flow, double max_flow, bool legend) {
  if (!std::isfinite(max_flow) || max_flow < 0)
    ThrowValue("max_flow: must be >= 0 (0 = the largest magnitude), got " +
               std::to_string(max_flow));
  const HeldMat f = FloatMap(flow, "flow", 2);
  cv::Mat picture;
  {
    py::gil_scoped_release release;
    const double saturation = FlowSaturation(f.mat, max_flow);
    picture = legend ? FlowPictureWithLegend(f.mat, saturation) : FlowToColor(f.mat, saturation);
  }
  return ToNumpy(picture);
}

py::object DepthToColorFn(const py::object& depth, const std::string& unit) {
  const HeldMat d = FloatMap(depth, "depth", 1);
  cv::Mat picture;
  {
    py::gil_scoped_release release;
    picture = RenderDepthPreview(d.mat, unit);
  }
  return ToNumpy(picture);
}

cv::Mat Bgr(const cv::Mat& image) {
  cv::Mat out;
  if (image.channels() == 1)
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4)
    cv::cvtColor(image, out, cv::COLOR_BGRA2BGR);
  else
    out = image;
  return out;
}

// The matches of `matches`: a PoseResult of pose() (its .matches), a record with x0, x1 (and
// inliers), or a pair (x0, x1).
void MatchesOf(const py::object& matches, Correspondences* m, py::object* inliers) {
  py::object source = matches;
  if (py::hasattr(source, "matches") && !source.attr("matches").is_none())
    source = source.attr("matches");
  if (py::hasattr(source, "x0") && py::hasattr(source, "x1")) {
    *m = MatchesArg(source.attr("x0"), source.attr("x1"), py::none(), "matches.x0", "matches.x1");
    if (inliers->is_none() && py::hasattr(source, "inliers")) *inliers = source.attr("inliers");
    return;
  }
  if (py::isinstance<py::tuple>(source) && py::len(source) == 2) {
    const py::tuple pair = source;
    *m = MatchesArg(pair[0], pair[1], py::none(), "matches[0]", "matches[1]");
    return;
  }
  ThrowType(
      "matches: expected a result of pose() (with .matches), a record with x0 and x1, or a "
      "pair (x0, x1), got " +
      std::string(py::str(py::type::of(matches))));
}

py::object PlotMatchesFn(const py::object& image0, const py::object& image1,
                         const py::object& matches, py::object inliers, int max_lines,
                         int thickness) {
  if (max_lines < 0)
    ThrowValue("max_lines: must be >= 0 (0 = all), got " + std::to_string(max_lines));
  if (thickness < 1) ThrowValue("thickness: must be at least 1, got " + std::to_string(thickness));
  const HeldMat a = Image8(image0, "image0"), b = Image8(image1, "image1");
  Correspondences m;
  MatchesOf(matches, &m, &inliers);
  std::vector<char> flags;  // empty: no inlier flags, every match in one colour
  if (!inliers.is_none()) {
    flags.assign(m.size(), 0);
    for (int i : Indices(inliers, "inliers", m.size())) flags[i] = 1;
  }
  cv::Mat canvas;
  {
    py::gil_scoped_release release;
    const cv::Mat left = Bgr(a.mat), right = Bgr(b.mat);
    canvas = cv::Mat(std::max(left.rows, right.rows), left.cols + right.cols, CV_8UC3,
                     cv::Scalar::all(0));
    left.copyTo(canvas(cv::Rect(0, 0, left.cols, left.rows)));
    right.copyTo(canvas(cv::Rect(left.cols, 0, right.cols, right.rows)));
    // Outliers first, inliers over them; an even subset when there are more than max_lines.
    std::vector<int> outliers, kept;
    for (size_t i = 0; i < m.size(); ++i)
      (!flags.empty() && !flags[i] ? outliers : kept).push_back(static_cast<int>(i));
    const int budget = max_lines > 0 ? max_lines : static_cast<int>(m.size());
    const int n_in = std::min<int>(static_cast<int>(kept.size()), budget);
    std::vector<int> order = EvenSubset(outliers, std::max(0, budget - n_in));
    for (int i : EvenSubset(kept, n_in)) order.push_back(i);
    const double shift = 16.0;  // sub-pixel drawing: 4 fractional bits
    const auto at = [&](const Eigen::Vector2d& p, double dx) {
      return cv::Point(static_cast<int>(std::lround((p.x() + dx) * shift)),
                       static_cast<int>(std::lround(p.y() * shift)));
    };
    for (int i : order) {
      const cv::Scalar colour = flags.empty() ? cv::Scalar(0, 220, 255)  // yellow
                                : flags[i]    ? cv::Scalar(0, 200, 0)    // green
                                              : cv::Scalar(0, 0, 230);      // red
      const cv::Point p0 = at(m.x0[i], 0), p1 = at(m.x1[i], left.cols);
      cv::line(canvas, p0, p1, colour, thickness, cv::LINE_AA, 4);
      cv::circle(canvas, p0, static_cast<int>(2 * shift), colour, thickness, cv::LINE_AA, 4);
      cv::circle(canvas, p1, static_cast<int>(2 * shift), colour, thickness, cv::LINE_AA, 4);
    }
  }
  return ToNumpy(canvas);
}

}  // namespace

void RegisterViz(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "viz", "Pictures as 8-bit BGR arrays: flows, depth maps, matches (cv2.imwrite-ready).");
  m.def("flow_to_color", &FlowToColorFn, py::arg("flow"), py::arg("max_flow") = 0.0,
        py::arg("legend") = true,
        "flow_to_color(flow, max_flow=0.0, legend=True) -> H x W x 3 uint8 (BGR)\n\n"
        "The Middlebury colour coding of a flow (hue = direction, saturation = magnitude up to\n"
        "max_flow; 0 = the largest known magnitude; unknown pixels black), with the colour-wheel\n"
        "legend and 'max N px' in the top-left corner: the picture `twoview flow` writes.");
  m.def("depth_to_color", &DepthToColorFn, py::arg("depth"), py::arg("unit") = "",
        "depth_to_color(depth, unit='') -> H x (W + 104) x 3 uint8 (BGR)\n\n"
        "Colour-mapped inverse depth (turbo, 2nd..98th percentile; unknown pixels black) with a\n"
        "labelled scale bar, and with a `unit` a caption below (24 more rows): the depth.png of\n"
        "`twoview depth`.");
  m.def("plot_matches", &PlotMatchesFn, py::arg("image0"), py::arg("image1"), py::arg("matches"),
        py::kw_only(), py::arg("inliers") = py::none(), py::arg("max_lines") = 1000,
        py::arg("thickness") = 1,
        "plot_matches(image0, image1, matches, *, inliers=None, max_lines=1000, thickness=1)\n"
        "    -> max(H0, H1) x (W0 + W1) x 3 uint8 (BGR)\n\n"
        "The two images side by side with a line per match: inliers green, outliers red\n"
        "(yellow without inlier flags). matches: a result of pose() (its .matches and "
        "inliers),\n"
        "a record with x0 and x1 (apply_mask's, sparse_match's), or a pair (x0, x1) of N x 2\n"
        "pixels; inliers: flags or indices (e.g. estimate_relative_pose(...).inliers). At most\n"
        "max_lines lines (an even subset, inliers first; 0 = all).");
}

}  // namespace twoview::python
