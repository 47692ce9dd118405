#include "experiments/pipelines/pair_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "geometry/util/input_error.h"
#include "learned/matching/min_image_size.h"

namespace twoview {
namespace {

// Downsamples by `factor` (INTER_AREA); returns the exact factor of the rounded width, which
// (as DownsampleToMaxSize) scales both axes of the camera.
double Downsample(double factor, cv::Mat* image) {
  const cv::Size size(static_cast<int>(std::lround(image->cols * factor)),
                      static_cast<int>(std::lround(image->rows * factor)));
  const int before = image->cols;
  cv::Mat small;
  cv::resize(*image, small, size, 0, 0, cv::INTER_AREA);
  *image = small;
  return static_cast<double>(image->cols) / before;
}

double MaxSizeFactor(int max_size, const cv::Mat& image) {
  const int longer = std::max(image.cols, image.rows);
  return max_size > 0 && longer > max_size ? static_cast<double>(max_size) / longer : 1.0;
}

}  // namespace

void CheckCameraFitsImage(const Camera& camera, const cv::Mat& image, const std::string& what) {
  if ((camera.width == 0 && camera.height == 0) ||
      (camera.width == image.cols && camera.height == image.rows))
    return;
  throw std::invalid_argument(what + ": camera is " + std::to_string(camera.width) + "x" +
                              std::to_string(camera.height) + " but its image is " +
                              std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                              " (scale the intrinsics to the image)");
}

namespace {

std::string SizeOf(const cv::Mat& image) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows);
}

// "`image0` a.png" for the name "image0 a.png": a key inside a message is marked, so that the
// command line shows its flag (experiments/cli/cli_messages.h).
std::string Mention(const std::string& name) {
  const size_t space = name.find(' ');
  return "`" + name.substr(0, space) + "`" + (space == std::string::npos ? "" : name.substr(space));
}

bool SameIntrinsics(const Camera& a, const Camera& b) {
  return a.model == b.model && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy &&
         a.distortion == b.distortion;
}

}  // namespace

void CheckPairImageSides(const cv::Mat& image0, const cv::Mat& image1, const PairNames& names,
                         const std::string& matcher_spec) {
  if (matcher_spec.empty()) return;
  CheckImageSizeForMatcher(image0.size(), names.image0, matcher_spec);
  CheckImageSizeForMatcher(image1.size(), names.image1, matcher_spec);
}

void CheckImagePair(const cv::Mat& image0, const cv::Mat& image1, const Camera& camera0,
                    const Camera& camera1, const PairNames& names,
                    const std::string& matcher_spec) {
  CheckPairImageSides(image0, image1, names, matcher_spec);
  CheckCameraFitsImage(camera0, image0, "camera0 (of " + names.image0 + ")");
  CheckCameraFitsImage(camera1, image1, "camera1 (of " + names.image1 + ")");
  const bool sizeless =
      camera0.width == 0 && camera0.height == 0 && camera1.width == 0 && camera1.height == 0;
  if (image0.size() != image1.size() && sizeless && SameIntrinsics(camera0, camera1))
    throw InputError(
        names.image1,
        "is " + SizeOf(image1) + " but " + Mention(names.image0) + " is " + SizeOf(image0) +
            ", and one camera without a size is given for both: its intrinsics "
            "fit one size only. Give image 1 its own camera (`camera1`), or give "
            "the camera its image size (a COLMAP line \"PINHOLE " +
            std::to_string(image0.cols) + " " + std::to_string(image0.rows) + " fx fy cx cy\")");
}

Camera ScaledPerAxis(const Camera& c, double sx, double sy) {
  Camera s = c;
  s.fx = sx * c.fx;
  s.fy = sy * c.fy;
  s.cx = sx * (c.cx + 0.5) - 0.5;
  s.cy = sy * (c.cy + 0.5) - 0.5;
  return s;
}

WorkingPair MakeWorkingPair(const cv::Mat& image0, const cv::Mat& image1, const Camera& camera0,
                            const Camera& camera1, int max_size, bool common_size) {
  WorkingPair w;
  w.image0 = image0;
  w.image1 = image1;
  w.camera0 = camera0;
  w.camera1 = camera1;
  if (common_size && image1.size() != image0.size()) {
    w.scale1 = {static_cast<double>(image0.cols) / image1.cols,
                static_cast<double>(image0.rows) / image1.rows};
    cv::resize(image1, w.image1, image0.size(), 0, 0,
               w.scale1.sx < 1 && w.scale1.sy < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    w.camera1 = ScaledPerAxis(camera1, w.scale1.sx, w.scale1.sy);
  }
  // The factor of image 0 applies to both, so that a pair of equal sizes stays equal.
  const double f = MaxSizeFactor(max_size, w.image0);
  if (f != 1.0) {
    const double a0 = Downsample(f, &w.image0), a1 = Downsample(f, &w.image1);
    w.camera0 = w.camera0.Scaled(a0);
    w.camera1 = w.camera1.Scaled(a1);
    w.scale0 = {w.scale0.sx * a0, w.scale0.sy * a0};
    w.scale1 = {w.scale1.sx * a1, w.scale1.sy * a1};
    w.scale = a0;
  }
  w.camera0.width = w.image0.cols, w.camera0.height = w.image0.rows;
  w.camera1.width = w.image1.cols, w.camera1.height = w.image1.rows;
  return w;
}

Correspondences MatchesWithRays(const Camera& camera0, const Camera& camera1,
                                const Correspondences& matches, std::vector<int>* kept) {
  Correspondences out;
  kept->clear();
  const bool distorted = camera0.HasDistortion() || camera1.HasDistortion();
  for (size_t i = 0; i < matches.size(); ++i) {
    if (distorted && !(camera0.PixelToNormalized(matches.x0[i]).allFinite() &&
                       camera1.PixelToNormalized(matches.x1[i]).allFinite()))
      continue;
    kept->push_back(static_cast<int>(i));
    out.x0.push_back(matches.x0[i]);
    out.x1.push_back(matches.x1[i]);
    if (!matches.confidence.empty()) out.confidence.push_back(matches.confidence[i]);
  }
  return out;
}

}  // namespace twoview
