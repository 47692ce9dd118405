#include "learned/sparse/array_matches.h"

#include <stdexcept>
#include <string>

namespace twoview {
namespace {

class ArrayMatches : public SparseMatcher {
 public:
  explicit ArrayMatches(Correspondences matches) : matches_(std::move(matches)) {
    if (matches_.x0.size() != matches_.x1.size())
      throw std::invalid_argument("matches: x0 and x1 must hold the same number of points");
    if (!matches_.confidence.empty() && matches_.confidence.size() != matches_.x0.size())
      throw std::invalid_argument("scores: expected one score per match");
  }
  Correspondences Match(const cv::Mat&, const cv::Mat&, std::map<std::string, double>*) override {
    return matches_;
  }
  std::string Name() const override { return "arrays"; }
  std::string Parameters() const override {
    return "matches=" + std::to_string(matches_.size()) +
           ",scores=" + (matches_.confidence.empty() ? "no" : "yes");
  }

 private:
  Correspondences matches_;
};

}  // namespace

std::unique_ptr<SparseMatcher> MakeArrayMatcher(Correspondences matches) {
  return std::make_unique<ArrayMatches>(std::move(matches));
}

}  // namespace twoview
