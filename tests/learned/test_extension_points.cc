// The worked examples of docs/design.md ("How to add ..."): a mask component, a flow matcher
// and a depth method, each defined and registered in this file alone, then used through the
// same spec strings as the built-in ones.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "geometry/pose/relative_pose_options.h"
#include "geometry/solvers/essential_solver.h"
#include "geometry/solvers/five_point_opengv.h"
#include "learned/depth/depth_estimator.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/match_mask.h"

namespace twoview {
namespace {

// A filter keeping every k-th candidate.
struct EveryKthOptions {
  int k = 2;
  static const OptionTable<EveryKthOptions>& Table() {
    static const auto t =
        OptionTable<EveryKthOptions>().Add("k", &EveryKthOptions::k, "keep every k-th", AtLeast(1));
    return t;
  }
};
class EveryKthMask : public MaskComponent {
 public:
  explicit EveryKthMask(const SpecParams& s) : o_(MaskOptions<EveryKthOptions>(s)) {}
  std::string Resolved() const override {
    return SpecText("every-kth", EveryKthOptions::Table(), o_);
  }
  void Filter(const FlowField&, const MaskContext&, MaskCandidates* c) const override {
    std::vector<char> keep(c->size());
    for (size_t i = 0; i < keep.size(); ++i) keep[i] = i % o_.k == 0;
    c->Keep(keep);
  }

 private:
  EveryKthOptions o_;
};
TWOVIEW_REGISTER(MaskComponents(),
                 (MaskEntry{"every-kth", "every k-th candidate (k)", false,
                            [](const SpecParams& s) { return std::make_unique<EveryKthMask>(s); }}))

// A matcher returning a constant flow.
class ConstantFlow : public FlowMatcher {
 public:
  explicit ConstantFlow(float u) : u_(u) {}
  FlowField Compute(const cv::Mat& image0, const cv::Mat&) override {
    return {cv::Mat(image0.size(), CV_32FC2, cv::Scalar(u_, 0)), cv::Mat()};
  }
  std::string Name() const override { return "constant"; }

 private:
  float u_;
};
TWOVIEW_REGISTER(FlowMatchers(),
                 (FlowMatcherEntry{"constant", "a constant flow (u)", false,
                                   [](const SpecParams& s) {
                                     s.CheckKeys({"u"});
                                     return std::make_unique<ConstantFlow>(s.GetDouble("u", 1));
                                   }}))

// A depth method returning a constant depth.
class ConstantDepth : public DepthEstimator {
 public:
  DepthMap Estimate(const DepthInput& in) override {
    DepthMap m;
    m.depth = cv::Mat(in.image0.size(), CV_32F, cv::Scalar(7.0f));
    m.confidence = cv::Mat(in.image0.size(), CV_32F, cv::Scalar(1.0f));
    return m;
  }
  std::string Name() const override { return "constant-depth"; }
  bool UsesHypotheses() const override { return false; }
};
TWOVIEW_REGISTER(DepthEstimators(), (DepthEstimatorEntry{"constant-depth", "depth 7 everywhere",
                                                         false, [](const SpecParams&) {
                                                           return std::make_unique<ConstantDepth>();
                                                         }}))

// A solver: OpenGV's Stewenius under another name.
TWOVIEW_REGISTER(EssentialSolvers(),
                 (EssentialSolverEntry{"my-5pt", "a copy of stewenius", 5, FivePointStewenius}))

TEST(ExtensionPoints, ARegisteredMaskWorksInSpecs) {
  const FlowField f{cv::Mat(48, 64, CV_32FC2, cv::Scalar(0, 0)), cv::Mat()};
  const MaskResult all = ApplyMask(MaskSpec::Parse("grid:stride=8"), f, MaskContext());
  const MaskResult half =
      ApplyMask(MaskSpec::Parse("grid:stride=8+every-kth:k=2"), f, MaskContext());
  EXPECT_EQ(all.num_kept(), 48);
  EXPECT_EQ(half.num_kept(), 24);
  EXPECT_EQ(half.parameters, "grid:stride=8+every-kth:k=2");
  EXPECT_THROW(MaskSpec::Parse("every-kth:k=0"), std::invalid_argument);
  EXPECT_THROW(MaskSpec::Parse("every-kth:j=3"), std::invalid_argument);
  EXPECT_NE(MaskComponents().Known().find("every-kth"), std::string::npos);
}

TEST(ExtensionPoints, ARegisteredMatcherAndDepthMethodAreMadeFromSpecs) {
  ASSERT_TRUE(IsFlowMatcherSpec("constant:u=2.5"));
  const cv::Mat img(10, 12, CV_8UC1, cv::Scalar(0));
  const FlowField f = MakeFlowMatcher("constant:u=2.5")->Compute(img, img);
  EXPECT_FLOAT_EQ(f.flow.at<cv::Vec2f>(3, 4)[0], 2.5f);
  EXPECT_THROW(MakeFlowMatcher("constant:v=1"), std::invalid_argument);

  DepthInput in;
  in.image0 = in.image1 = img;
  in.camera0 = in.camera1 = Camera(10, 10, 6, 5);
  in.cam1_from_cam0.t = Eigen::Vector3d(1, 0, 0);
  const DepthMap d = MakeDepthEstimator("constant-depth")->Estimate(in);
  EXPECT_FLOAT_EQ(d.depth.at<float>(2, 2), 7.0f);
}

TEST(ExtensionPoints, ARegisteredSolverIsASolverOption) {
  RelativePoseOptions o;
  RelativePoseOptions::Table().Set(&o, "solver", "my-5pt");
  EXPECT_EQ(o.solver, "my-5pt");
  EXPECT_EQ(EssentialSolvers().Get("my-5pt", "solver").sample_size, 5);
}

}  // namespace
}  // namespace twoview
