#include "learned/sparse/sparse_matcher.h"

#include <sstream>
#include <stdexcept>

#include <opencv2/features2d.hpp>

#include "learned/flow/opencv_flow.h"
#include "geometry/util/spec_params.h"

namespace twoview {
namespace {

// Detect + describe + brute-force k=2 matching with Lowe's ratio test, optionally mutual
// (the best match 1 -> 0 must point back). confidence = 1 - ratio.
class FeatureMatcher : public SparseMatcher {
 public:
  FeatureMatcher(std::string name, bool orb, bool mutual, const SpecParams& spec)
      : name_(std::move(name)), orb_(orb), mutual_(mutual) {
    spec.CheckKeys({"ratio", "max"});
    ratio_ = spec.GetDouble("ratio", 0.8);
    max_ = spec.GetInt("max", orb ? 5000 : 8000);
    if (!(ratio_ > 0 && ratio_ <= 1)) {
      throw std::invalid_argument("matcher '" + spec.text + "': ratio must be in (0, 1]");
    }
    if (max_ < 1) throw std::invalid_argument("matcher '" + spec.text + "': max must be >= 1");
  }

  Correspondences Match(const cv::Mat& image0, const cv::Mat& image1,
                        std::map<std::string, double>* counts) override {
    if (image0.empty() || image1.empty()) {
      throw std::invalid_argument("matcher '" + name_ + "': empty image");
    }
    cv::Ptr<cv::Feature2D> f;
    if (orb_) {
      f = cv::ORB::create(max_);
    } else {
      f = cv::SIFT::create(max_);
    }
    std::vector<cv::KeyPoint> k0, k1;
    cv::Mat d0, d1;
    f->detectAndCompute(ToGray8(image0), cv::noArray(), k0, d0);
    f->detectAndCompute(ToGray8(image1), cv::noArray(), k1, d1);
    Correspondences out;
    int raw = 0;
    if (k0.size() >= 2 && k1.size() >= 2) {
      cv::BFMatcher bf(orb_ ? cv::NORM_HAMMING : cv::NORM_L2);
      std::vector<std::vector<cv::DMatch>> knn01, knn10;
      bf.knnMatch(d0, d1, knn01, 2);
      if (mutual_) bf.knnMatch(d1, d0, knn10, 1);
      for (const auto& m : knn01) {
        if (m.size() < 2) continue;
        ++raw;
        const double ratio = m[1].distance > 0 ? m[0].distance / m[1].distance : 1.0;
        if (ratio >= ratio_) continue;
        if (mutual_ && (knn10[m[0].trainIdx].empty() ||
                        knn10[m[0].trainIdx][0].trainIdx != m[0].queryIdx)) {
          continue;
        }
        const cv::Point2f& p0 = k0[m[0].queryIdx].pt;
        const cv::Point2f& p1 = k1[m[0].trainIdx].pt;
        out.x0.emplace_back(p0.x, p0.y);
        out.x1.emplace_back(p1.x, p1.y);
        out.confidence.push_back(1.0 - ratio);
      }
    }
    if (counts) {
      (*counts)["keypoints0"] = static_cast<double>(k0.size());
      (*counts)["keypoints1"] = static_cast<double>(k1.size());
      (*counts)["raw_matches"] = raw;
      (*counts)["matches"] = static_cast<double>(out.size());
    }
    return out;
  }

  std::string Name() const override { return name_; }
  std::string Parameters() const override {
    std::ostringstream s;
    s << "ratio=" << ratio_ << ",max=" << max_ << ",mutual=" << (mutual_ ? 1 : 0);
    return s.str();
  }

 private:
  std::string name_;
  bool orb_, mutual_;
  double ratio_ = 0.8;
  int max_ = 8000;
};

}  // namespace

std::unique_ptr<SparseMatcher> MakeSparseMatcher(const std::string& spec) {
  const SpecParams p = ParseSpecParams(spec, "matcher");
  if (p.name == "sift") return std::make_unique<FeatureMatcher>("sift", false, false, p);
  if (p.name == "sift-mutual") return std::make_unique<FeatureMatcher>("sift-mutual", false, true, p);
  if (p.name == "orb") return std::make_unique<FeatureMatcher>("orb", true, false, p);
  throw std::invalid_argument("unknown sparse matcher '" + spec +
                              "' (known: sift, sift-mutual, orb)");
}

bool IsSparseMatcherSpec(const std::string& spec) {
  const std::string name = spec.substr(0, spec.find(':'));
  return name == "sift" || name == "sift-mutual" || name == "orb";
}

}  // namespace twoview
