#include "learned/depth/depth_estimator.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "learned/depth/depth_file_io.h"
#include "learned/depth/plane_sweep_depth.h"
#include "geometry/util/spec_params.h"
#include "learned/depth/triangulated_flow_depth.h"

namespace twoview {
namespace {

// A precomputed depth of image 0 ("file:PATH[,scale=S]"), resized (nearest) to the image.
class FileDepth : public DepthEstimator {
 public:
  FileDepth(std::string path, double png_scale) : path_(std::move(path)), png_scale_(png_scale) {}
  DepthMap Estimate(const DepthInput& input) override {
    input.Validate(false);
    DepthMap out;
    cv::Mat d = ReadDepthFile(path_, png_scale_);
    const cv::Size size = input.image0.size();
    if (d.size() != size) {
      const double ar_file = static_cast<double>(d.cols) / d.rows;
      const double ar_img = static_cast<double>(size.width) / size.height;
      if (std::abs(ar_file / ar_img - 1.0) > 0.02)
        throw std::invalid_argument(path_ + ": depth is " + std::to_string(d.cols) + "x" +
                                    std::to_string(d.rows) + ", not the aspect ratio of image 0");
      cv::resize(d, d, size, 0, 0, cv::INTER_NEAREST);
    }
    out.depth = d;
    out.confidence = cv::Mat(size, CV_32F, cv::Scalar(1.0f));
    out.confidence.setTo(0.0f, ValidDepthMask(d) == 0);
    out.counts["valid_pixels"] = CountValidDepth(d);
    return out;
  }
  std::string Name() const override { return "file"; }
  std::string Parameters() const override { return "path=" + path_ + ",scale=" + std::to_string(png_scale_); }
  bool UsesHypotheses() const override { return false; }

 private:
  std::string path_;
  double png_scale_;
};

}  // namespace

void DepthInput::Validate(bool check_hypotheses) const {
  if (image0.empty()) throw std::invalid_argument("image0: empty image");
  if (image1.empty()) throw std::invalid_argument("image1: empty image");
  if (image0.size() != image1.size())
    throw std::invalid_argument("images: sizes differ (" + std::to_string(image0.cols) + "x" +
                                std::to_string(image0.rows) + " vs " + std::to_string(image1.cols) +
                                "x" + std::to_string(image1.rows) + ")");
  if (image0.depth() != CV_8U || image1.depth() != CV_8U)
    throw std::invalid_argument("images: expected 8-bit images");
  camera0.Validate("intrinsics of image 0");
  camera1.Validate("intrinsics of image 1");
  const double tn = cam1_from_cam0.t.norm();
  if (!(tn > 0) || !std::isfinite(tn) || !cam1_from_cam0.R.allFinite())
    throw std::invalid_argument("pose: needs a finite rotation and a non-zero translation");
  if (check_hypotheses) {
    if (!(min_depth > 0) || !std::isfinite(min_depth))
      throw std::invalid_argument("min depth: must be positive, got " + std::to_string(min_depth));
    if (num_hypotheses < 2)
      throw std::invalid_argument("number of hypotheses: must be at least 2, got " +
                                  std::to_string(num_hypotheses));
  }
}

cv::Mat ValidDepthMask(const cv::Mat& depth) {
  CV_Assert(depth.type() == CV_32FC1);
  cv::Mat mask(depth.size(), CV_8U);
  for (int y = 0; y < depth.rows; ++y) {
    const float* d = depth.ptr<float>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < depth.cols; ++x) m[x] = std::isfinite(d[x]) && d[x] > 0 ? 255 : 0;
  }
  return mask;
}

int CountValidDepth(const cv::Mat& depth) { return cv::countNonZero(ValidDepthMask(depth)); }

cv::Mat ToGrayFloat(const cv::Mat& image) {
  cv::Mat gray, out;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else gray = image;
  gray.convertTo(out, CV_32F);
  return out;
}

std::unique_ptr<DepthEstimator> MakeDepthEstimator(const std::string& spec) {
  if (spec.rfind("file:", 0) == 0) {
    std::string path = spec.substr(5);
    double scale = 1000.0;
    const auto comma = path.rfind(",scale=");
    if (comma != std::string::npos) {
      try {
        scale = std::stod(path.substr(comma + 7));
      } catch (const std::exception&) {
        throw std::invalid_argument("--method '" + spec + "': bad scale");
      }
      path = path.substr(0, comma);
      if (!(scale > 0)) throw std::invalid_argument("--method '" + spec + "': scale must be positive");
    }
    if (path.empty()) throw std::invalid_argument("--method '" + spec + "': empty path");
    return std::make_unique<FileDepth>(path, scale);
  }
  if (spec.rfind("torchscript:", 0) == 0) {
    const std::string path = spec.substr(12);
    if (path.empty()) throw std::invalid_argument("--method '" + spec + "': empty path");
#ifdef TWOVIEW_HAVE_TORCH
    return MakeTorchScriptDepthEstimator(path);
#else
    throw std::invalid_argument("--method '" + spec +
                                "': this build has no libtorch (TorchScript depth is disabled)");
#endif
  }
  const SpecParams p = ParseSpecParams(spec, "--method");
  if (p.name == "plane-sweep") return std::make_unique<PlaneSweepDepth>(PlaneSweepOptions::FromSpec(spec));
  if (p.name == "triangulate") {
    p.CheckKeys({"flow", "max_epipolar_px", "min_angle_deg"});
    TriangulatedFlowOptions o;
    if (p.Has("flow")) o.flow = p.values.at("flow");
    o.max_epipolar_px = p.GetDouble("max_epipolar_px", o.max_epipolar_px);
    o.min_angle_deg = p.GetDouble("min_angle_deg", o.min_angle_deg);
    return std::make_unique<TriangulatedFlowDepth>(o);
  }
  throw std::invalid_argument("--method '" + spec +
                              "': unknown depth method (plane-sweep, triangulate, torchscript:PATH, "
                              "file:PATH)");
}

}  // namespace twoview
