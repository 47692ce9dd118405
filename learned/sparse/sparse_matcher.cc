#include "learned/sparse/sparse_matcher.h"

#include <sstream>
#include <stdexcept>

#include <opencv2/features2d.hpp>

#include "geometry/util/spec_params.h"
#include "learned/image/image_convert.h"

namespace twoview {
namespace {

struct FeatureOptions {
  double ratio = 0.8;  // Lowe's ratio test
  int max = 8000;      // features per image
  static const OptionTable<FeatureOptions>& Table() {
    static const auto t =
        OptionTable<FeatureOptions>()
            .Add("ratio", &FeatureOptions::ratio, "Lowe's ratio",
                 [](const double& r) { return r > 0 && r <= 1 ? "" : "must be in (0, 1]"; })
            .Add("max", &FeatureOptions::max, "features per image", AtLeast(1));
    return t;
  }
};

// Detect + describe + brute-force k=2 matching with Lowe's ratio test, optionally mutual
// (the best match 1 -> 0 must point back). confidence = 1 - ratio.
class FeatureMatcher : public SparseMatcher {
 public:
  FeatureMatcher(std::string name, bool orb, bool mutual, const SpecParams& spec)
      : name_(std::move(name)), orb_(orb), mutual_(mutual) {
    FeatureOptions o;
    o.max = orb ? 5000 : 8000;
    o = SpecOptionsFrom(FeatureOptions::Table(), spec, "matcher", o);
    ratio_ = o.ratio;
    max_ = o.max;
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
        if (mutual_ &&
            (knn10[m[0].trainIdx].empty() || knn10[m[0].trainIdx][0].trainIdx != m[0].queryIdx)) {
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

SparseMatcherEntry Feature(const char* name, const char* help, bool orb, bool mutual) {
  return {name, WithKeys(help, FeatureOptions::Table()), [name, orb, mutual](const SpecParams& s) {
            return std::make_unique<FeatureMatcher>(name, orb, mutual, s);
          }};
}

}  // namespace

Registry<SparseMatcherEntry>& SparseMatchers() {
  static Registry<SparseMatcherEntry> registry("sparse matcher");
  return registry;
}

TWOVIEW_REGISTER(SparseMatchers(), Feature("sift", "SIFT + ratio test", false, false))
TWOVIEW_REGISTER(SparseMatchers(),
                 Feature("sift-mutual", "SIFT + ratio test + mutual check", false, true))
TWOVIEW_REGISTER(SparseMatchers(), Feature("orb", "ORB + ratio test", true, false))

std::unique_ptr<SparseMatcher> MakeSparseMatcher(const std::string& spec) {
  const SpecParams p = ParseSpecParams(spec, "matcher");
  const SparseMatcherEntry* e = SparseMatchers().Find(p.name);
  if (!e) throw std::invalid_argument(SparseMatchers().Unknown(spec));
  return e->make(p);
}

bool IsSparseMatcherSpec(const std::string& spec) {
  return SparseMatchers().Find(spec.substr(0, spec.find(':'))) != nullptr;
}

}  // namespace twoview
