// `twoview pose --baseline NAME`: the same JSON object as our pipeline plus the baseline's own
// counts; an unknown name is bad input (one line naming it, exit 2).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_test_util.h"

namespace twoview::testing {
namespace {

std::string SampleArgs() {
  return "pose --image0 " + SamplePath("rgb0.png") + " --image1 " + SamplePath("rgb1.png") +
         " --intrinsics " + SampleIntrinsics() + " --gt-pose " + SamplePath("T_0to1.txt");
}

TEST(BaselineCli, OpenCvMagsacWritesPoseJson) {
  TempDir dir;
  const std::string out = dir / "result.json";
  const CommandResult r =
      RunTwoview(SampleArgs() + " --baseline opencv-magsac --seed 3 --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_LT(j.at("errors").at("rotation_deg").get<double>(), 2.0);
  EXPECT_LT(j.at("errors").at("translation_deg").get<double>(), 10.0);
  EXPECT_EQ(j.at("counts").at("inliers").get<double>(), j.at("num_inliers").get<double>());
  EXPECT_EQ(j.at("counts").at("raw_matches").get<double>(), j.at("num_matches").get<double>());
  EXPECT_GT(j.at("num_inliers").get<int>(), 100);
}

TEST(BaselineCli, ColmapTwoViewWritesItsCounts) {
  TempDir dir;
  const std::string out = dir / "result.json";
  const CommandResult r = RunTwoview(SampleArgs() + " --baseline colmap-two-view --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(j.at("status"), "ok");
  for (const char* key : {"keypoints0", "keypoints1", "raw_matches", "inliers"})
    EXPECT_GT(j.at("counts").at(key).get<double>(), 100) << key;
  EXPECT_LT(j.at("errors").at("translation_deg").get<double>(), 12.0);
}

TEST(BaselineCli, UnknownBaselineIsNamed) {
  TempDir dir;
  const std::string out = dir / "result.json";
  const CommandResult r = RunTwoview(SampleArgs() + " --baseline no-such --output " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no-such"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace twoview::testing
