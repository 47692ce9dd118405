// Sparse feature matching (for comparison with dense flow): SIFT with the ratio test, ORB.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "geometry/core/types.h"
#include "geometry/util/input_limits.h"
#include "geometry/util/registry.h"
#include "geometry/util/spec_params.h"

namespace twoview {

class SparseMatcher {
 public:
  virtual ~SparseMatcher() = default;
  // Returns pixel matches; `confidence` is filled (e.g. 1 - ratio) so PROSAC can use it.
  // Extra counts (keypoints0/1, raw_matches) go to `counts` when not null.
  virtual Correspondences Match(const cv::Mat& image0, const cv::Mat& image1,
                                std::map<std::string, double>* counts = nullptr) = 0;
  virtual std::string Name() const = 0;
  virtual std::string Parameters() const { return ""; }
};

// A registered sparse matcher ("name[:key=value,...]"), one file that registers itself.
struct SparseMatcherEntry {
  std::string name;
  std::string help;
  std::function<std::unique_ptr<SparseMatcher>(const SpecParams&)> make;
  int min_side = kMinImageSide;  // the smallest width and height it takes
};
Registry<SparseMatcherEntry>& SparseMatchers();

// "sift", "sift-mutual", "orb", ...; throws std::invalid_argument for an unknown spec.
std::unique_ptr<SparseMatcher> MakeSparseMatcher(const std::string& spec);
bool IsSparseMatcherSpec(const std::string& spec);

}  // namespace twoview
