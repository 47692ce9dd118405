// `twoview flow` end to end on the shipped Middlebury pair, and its bad-input handling.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "learned/flow/flow_io.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;

const std::string kPair = std::string(TWOVIEW_SOURCE_DIR) + "/tests/data/middlebury/RubberWhale/";

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun Twoview(const std::string& args) {
  CliRun r;
  FILE* p = ::popen((std::string(TWOVIEW_BINARY) + " " + args + " 2>/dev/null").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class FlowCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twoview_flow_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& n) const { return (dir_ / n).string(); }
  std::string Images() const {
    return "--image0 " + kPair + "frame10.png --image1 " + kPair + "frame11.png";
  }
  fs::path dir_;
};

TEST_F(FlowCli, WritesFlowPictureAndReportsEpe) {
  const CliRun r =
      Twoview("flow " + Images() + " --matcher dis --output " + Path("f.npy") + " --visualize " +
              Path("f.png") + " --gt " + kPair + "flow10.flo" + " --backward " + Path("f.bwd.npy"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["matcher"], "dis-medium");
  EXPECT_EQ(j["width"], 584);
  EXPECT_LT(j["gt"]["epe"].get<double>(), 0.33);
  EXPECT_GT(j["gt"]["epe"].get<double>(), 0.05);
  EXPECT_LT(j["gt"]["over3_pct"].get<double>(), 1.0);
  EXPECT_GT(j["forward_backward"]["consistent_1px_pct"].get<double>(), 80.0);
  const cv::Mat flow = ReadFlowFile(Path("f.npy"));
  EXPECT_EQ(flow.size(), cv::Size(584, 388));
  const cv::Mat pic = cv::imread(Path("f.png"));
  EXPECT_EQ(pic.size(), cv::Size(584, 388));

  // The written flow plugged back in as a precomputed file gives the same EPE, and its
  // backward companion feeds the forward-backward statistics.
  const CliRun back =
      Twoview("flow " + Images() + " --matcher file:" + Path("f.npy") + " --output " +
              Path("g.flo") + " --gt " + kPair + "flow10.flo" + " --backward " + Path("g.bwd.flo"));
  ASSERT_EQ(back.code, 0) << back.out;
  const auto k = nlohmann::json::parse(back.out);
  EXPECT_NEAR(k["gt"]["epe"].get<double>(), j["gt"]["epe"].get<double>(), 1e-9);
  EXPECT_NEAR(k["forward_backward"]["mean_error_px"].get<double>(),
              j["forward_backward"]["mean_error_px"].get<double>(), 1e-9);
}

TEST_F(FlowCli, BadInputsExitWithCode2AndLeaveNoOutput) {
  const std::string out = " --output " + Path("o.flo");
  const std::string gt = " --gt " + kPair + "flow10.flo";
  EXPECT_EQ(
      Twoview("flow --image0 " + Path("none.png") + " --image1 " + kPair + "frame11.png" + out)
          .code,
      2);
  EXPECT_EQ(Twoview("flow " + Images() + " --matcher bogus" + out).code, 2);
  EXPECT_EQ(Twoview("flow " + Images() + " --output " + Path("o.txt")).code, 2);
  EXPECT_EQ(Twoview("flow " + Images() + out + " --visualize " + Path("v.xyz")).code, 2);
  EXPECT_EQ(Twoview("flow " + Images() + out + " --gt " + Path("missing.flo")).code, 2);
  // Ground truth of the wrong size.
  WriteFlowFile(Path("small.flo"), cv::Mat::zeros(10, 10, CV_32FC2));
  EXPECT_EQ(Twoview("flow " + Images() + out + " --gt " + Path("small.flo")).code, 2);
  // A precomputed flow of the wrong size.
  EXPECT_EQ(Twoview("flow " + Images() + out + " --matcher file:" + Path("small.flo")).code, 2);
  // Images of different sizes work, but not with a backward flow.
  cv::imwrite(Path("tiny.png"), cv::Mat::zeros(20, 20, CV_8UC3));
  EXPECT_EQ(Twoview("flow --image0 " + kPair + "frame10.png --image1 " + Path("tiny.png") + out +
                    " --backward " + Path("b.flo"))
                .code,
            2);
  EXPECT_FALSE(fs::exists(Path("o.flo")));
  EXPECT_FALSE(fs::exists(Path("o.txt")));
}

}  // namespace
}  // namespace twoview
