// Depth methods in studies: a rendered rectified pair in the Middlebury layout (slanted
// textured plane, known disparity) through `depth:` methods, the report's depth columns, and
// the config checks of the depth keys.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/datasets/readers.h"
#include "experiments/reports/report_table.h"
#include "experiments/studies/study_config.h"
#include "experiments/studies/study_depth.h"
#include "experiments/studies/study_runner.h"
#include "learned/depth/depth_file_io.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const std::string dir =
      fs::path(testing::TempDir() + "/twoview_study_depth_" + name).lexically_normal().string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A slanted plane seen by a rectified pair: disparity d(x, y) = 20 + 0.05 x + 0.02 y, so
// image1(x - d, y) = image0(x, y) (an affine warp).
void RenderRectified(cv::Mat* image0_out, cv::Mat* image1_out, cv::Mat* disparity) {
  const int w = 320, h = 240;
  cv::RNG rng(5);
  cv::Mat acc(h, w + 80, CV_32F, cv::Scalar(0));
  for (int cells : {6, 18, 60}) {
    cv::Mat coarse(cells * h / w + 2, cells + 2, CV_32F), up;
    rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::resize(coarse, up, acc.size(), 0, 0, cv::INTER_CUBIC);
    acc += up;
  }
  cv::Mat texture;
  cv::normalize(acc, acc, 0, 255, cv::NORM_MINMAX);
  acc.convertTo(texture, CV_8U);
  const cv::Mat image0 = texture(cv::Rect(0, 0, w, h)).clone();
  // x1 = x0 - d(x0, y0) = 0.95 x0 - 0.02 y0 - 20: image1 = image0 warped by that affine map.
  const cv::Mat A = (cv::Mat_<double>(2, 3) << 0.95, -0.02, -20.0, 0.0, 1.0, 0.0);
  cv::Mat image1;
  cv::warpAffine(texture(cv::Rect(0, 0, w + 80, h)), image1, A, cv::Size(w, h), cv::INTER_LINEAR,
                 cv::BORDER_REFLECT);
  disparity->create(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      disparity->at<float>(y, x) = static_cast<float>(20 + 0.05 * x + 0.02 * y);
  *image0_out = image0;
  *image1_out = image1;
}

// The Middlebury 2003 layout: im2.png, im6.png and disp2.png (disparity * 4), no calibration.
void WriteRectifiedScene(const std::string& dir) {
  cv::Mat image0, image1, disparity, disp8;
  RenderRectified(&image0, &image1, &disparity);
  disparity.convertTo(disp8, CV_8U, 4.0);  // rounds to 1/4 px
  fs::create_directories(dir);
  cv::imwrite(dir + "/im2.png", image0);
  cv::imwrite(dir + "/im6.png", image1);
  cv::imwrite(dir + "/disp2.png", disp8);
}

// The Middlebury 2014 layout: im0.png, im1.png, disp0.pfm and calib.txt (f = 300 px,
// baseline 100 mm), so depth is metric: Z = 300 * 0.1 / d.
void WriteCalibratedScene(const std::string& dir) {
  cv::Mat image0, image1, disparity;
  RenderRectified(&image0, &image1, &disparity);
  fs::create_directories(dir);
  cv::imwrite(dir + "/im0.png", image0);
  cv::imwrite(dir + "/im1.png", image1);
  WritePfm(dir + "/disp0.pfm", disparity);
  std::ofstream(dir + "/calib.txt") << "cam0=[300 0 159.5; 0 300 119.5; 0 0 1]\n"
                                       "cam1=[300 0 159.5; 0 300 119.5; 0 0 1]\n"
                                       "doffs=0\nbaseline=100\nwidth=320\nheight=240\n";
}

std::string Config(const std::string& root) {
  return "name: depth_test\n"
         "datasets:\n"
         "  - {type: middlebury-stereo, name: rendered, path: " +
         root +
         ", disparity_divisor: 4,"
         " intrinsics: \"300,300,159.5,119.5\"}\n"
         "methods:\n"
         "  - {depth: [plane-sweep, triangulate], depth_pose: gt}\n"
         "  - {depth: plane-sweep, depth_pose: gt, refine_pose: rotation, num_hypotheses: 48, "
         "name: polished}\n";
}

TEST(StudyDepth, RenderedRectifiedPairThroughDepthMethods) {
  const std::string dir = TempDir("run");
  WriteRectifiedScene(dir + "/scenes/slanted");
  const StudyConfig c = ParseStudyConfig(Config(dir + "/scenes"), dir + "/s.yaml", dir);
  ASSERT_EQ(c.methods.size(), 3u);
  EXPECT_EQ(c.methods[0].name, "plane-sweep");
  EXPECT_EQ(c.methods[1].name, "triangulate");
  EXPECT_TRUE(c.methods[2].is_depth);
  EXPECT_EQ(c.methods[2].params["num_hypotheses"], 48);
  EXPECT_EQ(c.methods[2].params["refine_pose"], "rotation");

  StudyRunOptions o;
  o.progress = false;
  o.output = dir + "/r.jsonl";
  const StudyRunSummary s = RunStudy(c, o);
  EXPECT_EQ(s.ran, 3);
  EXPECT_EQ(s.not_ok, 0);
  const auto lines = ReadResultLines({o.output});
  ASSERT_EQ(lines.size(), 3u);
  for (const auto& l : lines) {
    SCOPED_TRACE(l.dump());
    ASSERT_EQ(l["status"], "ok");
    EXPECT_EQ(l["pose_source"], "gt");
    const auto& m = l["depth_metrics"];
    // Every pixel scored (holes as the median prediction); measured: plane sweep 0.0052
    // (0.0101 polished with 48 planes), triangulated DIS flow 0.0165 (0.0058 on its own 98 %
    // of the pixels, under valid_only); the GT disparity is quantized to 1/4 px on 20-41 px
    // (up to 0.6 % relative error alone).
    EXPECT_LT(m["abs_rel"].get<double>(), l["method"] == "triangulate" ? 0.025 : 0.015);
    EXPECT_LT(m["valid_only"]["abs_rel"].get<double>(),
              l["method"] == "triangulate" ? 0.012 : 0.015);
    EXPECT_GT(m["a1"].get<double>(), 0.97);
    EXPECT_GT(m["coverage"].get<double>(), 0.6);
    EXPECT_TRUE(m.contains("bad_1"));  // disparity GT: bad-N rates in disparity pixels
  }
  EXPECT_TRUE(lines[2]["pose_refinement"]["ok"].get<bool>());
  // The report picks the depth columns for depth-only results.
  ASSERT_TRUE(AllDepthResults(lines));
  ReportOptions ro;
  ro.columns = DefaultDepthReportColumns();
  const auto groups = SummarizeResults(lines, ro.group_by);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_NEAR(groups[0].depth_mean.at("abs_rel"),
              lines[0]["depth_metrics"]["abs_rel"].get<double>(), 1e-12);
  EXPECT_TRUE(std::isnan(groups[0].auc5));  // no pose columns for depth lines
  EXPECT_NE(FormatReport(groups, ro).find("| Abs Rel |"), std::string::npos);
}

// Over its memory budget the sweep runs on downsampled images (recorded) and is scored at
// the ground truth's size, where it used to refuse.
TEST(StudyDepth, OverTheMemoryBudgetTheImagesAreDownsampled) {
  const std::string dir = TempDir("budget");
  WriteRectifiedScene(dir + "/scenes/slanted");
  const std::string config =
      "name: depth_budget\n"
      "datasets:\n"
      "  - {type: middlebury-stereo, name: rendered, path: " +
      dir +
      "/scenes, disparity_divisor: 4, intrinsics: \"300,300,159.5,119.5\"}\n"
      "methods:\n"
      "  - {depth: \"plane-sweep:budget_mb=4\", depth_pose: gt, name: small}\n";
  StudyRunOptions o;
  o.progress = false;
  o.output = dir + "/r.jsonl";
  const StudyRunSummary s = RunStudy(ParseStudyConfig(config, dir + "/s.yaml", dir), o);
  EXPECT_EQ(s.not_ok, 0);
  const auto lines = ReadResultLines({o.output});
  ASSERT_EQ(lines.size(), 1u);
  const auto& l = lines[0];
  SCOPED_TRACE(l.dump());
  ASSERT_EQ(l["status"], "ok");
  // 320 x 240 x 64 planes, two views of 3 bytes a cell: 28.1 MiB, over 4 MiB.
  EXPECT_EQ(l["memory_downsample"]["from"], nlohmann::json({320, 240}));
  EXPECT_LT(l["memory_downsample"]["to"][0].get<int>(), 320 / 2);
  EXPECT_EQ(l["depth_metrics"]["num_gt_valid"].get<int>(),
            l["depth_metrics"]["num_scored"].get<int>());
  EXPECT_LT(l["depth_metrics"]["abs_rel"].get<double>(), 0.05);
}

TEST(StudyDepth, GroundTruthMapsBecomeDepth) {
  const std::string dir = TempDir("gt");
  WriteRectifiedScene(dir + "/slanted");
  datasets::MiddleburyStereoOptions mo;
  mo.path = dir + "/slanted";
  mo.disparity_divisor = 4;
  mo.focal_factor = 1.2;
  const auto pairs = datasets::ReadMiddleburyStereo(mo);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_TRUE(pairs[0].intrinsics_known);
  EXPECT_DOUBLE_EQ(pairs[0].camera0.fx, 1.2 * 320);
  EXPECT_DOUBLE_EQ(pairs[0].camera0.cx, 159.5);
  ASSERT_TRUE(HasDepthGroundTruth(pairs[0]));
  double fb = 0;
  const cv::Mat depth = ReadGroundTruthDepthMap(pairs[0], &fb);
  EXPECT_EQ(fb, 1.0);
  // Pixel (100, 50): disparity round(4 * 26) / 4 = 26 -> depth 1 / 26.
  EXPECT_NEAR(depth.at<float>(50, 100), 1.0 / 26.0, 1e-7);
}

TEST(StudyDepth, GroundTruthScaleOnACalibratedPair) {
  // The paper's protocol: depth at unit baseline times |t_gt|, no per-image alignment.
  const std::string dir = TempDir("gtscale");
  WriteCalibratedScene(dir + "/scenes/calibrated");
  WriteRectifiedScene(dir + "/scenes/uncalibrated");
  const std::string config =
      "datasets:\n"
      "  - {type: middlebury-stereo, path: " +
      dir +
      "/scenes, disparity_divisor: 4, intrinsics: \"300,300,159.5,119.5\"}\n"
      "methods:\n"
      "  - {depth: plane-sweep, depth_scale: gt}\n";
  const StudyConfig c = ParseStudyConfig(config, dir + "/s.yaml", dir);
  StudyRunOptions o;
  o.progress = false;
  o.output = dir + "/r.jsonl";
  RunStudy(c, o);
  const auto lines = ReadResultLines({o.output});
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& l : lines) {
    SCOPED_TRACE(l.dump());
    EXPECT_EQ(l["depth_scale"], "gt");
    if (l["pair"] == "calibrated") {
      ASSERT_EQ(l["status"], "ok");
      EXPECT_NEAR(l["depth_metrics"]["scale"].get<double>(), 0.1, 1e-12);  // |t_gt| = 100 mm
      EXPECT_LT(l["depth_metrics"]["abs_rel"].get<double>(), 0.005);       // measured 0.0020
      EXPECT_LT(l["depth_metrics"]["bad_1"].get<double>(),
                0.01);  // fb = 300 * 0.1: pixels; measured 0.001
    } else {
      EXPECT_EQ(l["status"], "failed");  // no metric baseline
      EXPECT_NE(l["detail"].get<std::string>().find("no metric baseline"), std::string::npos);
    }
  }
}

TEST(StudyDepth, ConfigErrorsNameTheEntry) {
  auto error = [](const std::string& methods) {
    try {
      ParseStudyConfig("datasets: [{type: synthetic, count: 1}]\nmethods:\n" + methods, "c.yaml",
                       ".");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("  - {depth: plane-sweep, depth_pose: sideways}\n")
                .find("depth_pose: must be gt or estimated"),
            std::string::npos);
  EXPECT_NE(error("  - {refine_pose: rotation}\n").find("refine_pose: needs a 'depth' method"),
            std::string::npos);
  EXPECT_NE(error("  - {depth: triangulate, depth_scale: mean}\n")
                .find("depth_scale: must be median or gt"),
            std::string::npos);
  // A study's error names the YAML key, not the command-line flag.
  const std::string twice = error("  - {depth: plane-sweep, refine_pose: twice}\n");
  EXPECT_NE(twice.find("c.yaml: method 1: refine_pose: must be none, rotation or full"),
            std::string::npos)
      << twice;
  EXPECT_EQ(twice.find("--refine-pose"), std::string::npos) << twice;
  EXPECT_NE(error("  - {depth: bogus}\n").find("c.yaml: method 1"), std::string::npos);
  EXPECT_NE(
      error("  - {depth: plane-sweep, baseline: opencv-magsac}\n").find("cannot have a baseline"),
      std::string::npos);
}

TEST(StudyDepth, SyntheticPairsAreLeftOutOfDepthMethods) {
  const StudyConfig c = ParseStudyConfig(
      "datasets: [{type: synthetic, count: 3}]\nmethods:\n  - {depth: triangulate}\n  - "
      "{threshold_px: 1}\n",
      "c.yaml", ".");
  std::vector<std::vector<DatasetPair>> pairs;
  for (const auto& d : c.datasets) pairs.push_back(LoadDataset(d, "."));
  std::string note;
  const auto jobs = BuildStudyJobs(c, pairs, &note);
  EXPECT_EQ(jobs.size(), 3u);  // the pose method only
  EXPECT_NE(note.find("3 jobs of depth methods on pairs without ground-truth depth"),
            std::string::npos)
      << note;
}

}  // namespace
}  // namespace twoview
