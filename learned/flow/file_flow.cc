#include "learned/flow/file_flow.h"

#include <stdexcept>

#include "geometry/util/file_read.h"
#include "learned/flow/flow_io.h"

namespace twoview {
namespace {

class FileFlow : public FlowMatcher {
 public:
  explicit FileFlow(std::string path) : path_(std::move(path)) {
    if (path_.empty()) throw std::invalid_argument("matcher 'file:': empty path");
  }
  FlowField Compute(const cv::Mat& image0, const cv::Mat&) override {
    return Load(path_, image0.size());
  }
  FlowField ComputeBackward(const cv::Mat& image0, const cv::Mat&) override {
    const std::string bwd = CompanionPath(path_, ".bwd" + Ext());
    if (!IsRegularFile(bwd)) {
      throw std::invalid_argument("matcher 'file:" + path_ +
                                  "': the forward-backward check needs the backward flow "
                                  "(image 1 -> image 0) in '" +
                                  bwd + "'");
    }
    return Load(bwd, image0.size());
  }
  std::string Name() const override { return "file"; }
  std::string Parameters() const override { return "path=" + path_; }

 private:
  std::string Ext() const {
    const auto dot = path_.find_last_of('.');
    const auto slash = path_.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    return path_.substr(dot);
  }
  static FlowField Load(const std::string& path, const cv::Size& image_size) {
    FlowField f = ReadFlowWithConfidence(path);
    if (!image_size.empty() && f.flow.size() != image_size) {
      throw std::invalid_argument("flow file '" + path + "': flow is " +
                                  std::to_string(f.flow.cols) + "x" + std::to_string(f.flow.rows) +
                                  " but the images are " + std::to_string(image_size.width) + "x" +
                                  std::to_string(image_size.height));
    }
    return f;
  }
  std::string path_;
};

}  // namespace

TWOVIEW_REGISTER(FlowMatchers(),
                 (FlowMatcherEntry{
                     "file", "precomputed flow file: file:PATH (.flo, .pfm, KITTI .png, .npy)",
                     true, [](const SpecParams& s) { return MakeFileFlowMatcher(s.argument); }}))

std::unique_ptr<FlowMatcher> MakeFileFlowMatcher(const std::string& path) {
  return std::make_unique<FileFlow>(path);
}

}  // namespace twoview
