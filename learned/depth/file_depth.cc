// Depth method `file`: a precomputed depth of image 0 ("file:PATH[,scale=S]"), resized
// (nearest) to the image; PNG values are divided by S (default 1000).
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "learned/depth/depth_estimator.h"
#include "learned/depth/depth_file_io.h"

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
  std::string Parameters() const override {
    return "path=" + path_ + ",scale=" + std::to_string(png_scale_);
  }
  bool UsesHypotheses() const override { return false; }

 private:
  std::string path_;
  double png_scale_;
};

std::unique_ptr<DepthEstimator> MakeFileDepth(const SpecParams& spec) {
  std::string path = spec.argument;
  double scale = 1000.0;
  const auto comma = path.rfind(",scale=");
  if (comma != std::string::npos) {
    try {
      scale = std::stod(path.substr(comma + 7));
    } catch (const std::exception&) {
      throw std::invalid_argument("method '" + spec.text + "': bad scale");
    }
    path = path.substr(0, comma);
    if (!(scale > 0))
      throw std::invalid_argument("method '" + spec.text + "': scale must be positive");
  }
  if (path.empty()) throw std::invalid_argument("method '" + spec.text + "': empty path");
  return std::make_unique<FileDepth>(path, scale);
}

}  // namespace

TWOVIEW_REGISTER(DepthEstimators(),
                 (DepthEstimatorEntry{
                     "file",
                     "a precomputed depth: file:PATH[,scale=S] (.pfm, .npy, 16-bit .png / S)", true,
                     MakeFileDepth}))

}  // namespace twoview
