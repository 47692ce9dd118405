// The records of results (experiments/io/*ToJson), made from real runs (the sample pair, a
// synthetic scene, a tiny study), against docs/schema: required keys present, no key outside
// the schema where it fixes its keys, and the same names for the same numbers across records
// (a pose's counts and the degeneracy report, the depth result and the polish / d_min records).
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/io/command_json.h"
#include "experiments/io/depth_record.h"
#include "experiments/io/estimate_records.h"
#include "experiments/io/match_records.h"
#include "experiments/io/metric_records.h"
#include "experiments/io/pose_json.h"
#include "experiments/io/scene_json.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "experiments/studies/study_config.h"
#include "experiments/studies/study_depth.h"
#include "experiments/studies/study_runner.h"
#include "geometry/core/normalized_matches.h"
#include "geometry/pose/estimate_relative_pose.h"
#include "learned/flow/flow_matcher.h"
#include "tests/support/cli_test_util.h"
#include "tests/support/json_schema_check.h"

namespace twoview::testing {
namespace {

// The schema at "file.json" or "file.json#/json/pointer", and the file it is in.
std::pair<nlohmann::json, nlohmann::json> Load(const std::string& location) {
  const size_t hash = location.find('#');
  std::ifstream in(std::string(TWOVIEW_SOURCE_DIR) + "/docs/schema/" + location.substr(0, hash));
  const nlohmann::json root = nlohmann::json::parse(in);
  if (hash == std::string::npos) return {root, root};
  return {root.at(nlohmann::json::json_pointer(location.substr(hash + 1))), root};
}

// A record checked as the schema says, with the record's own required keys (x-python's) when
// it is only a part of what the command writes.
void ExpectRecordConforms(const std::string& location, const nlohmann::json& record,
                          bool stamped = false) {
  auto [schema, root] = Load(location);
  if (!stamped && schema.contains("x-python") && schema["x-python"].contains("required"))
    schema["required"] = schema["x-python"]["required"];
  std::vector<std::string> problems;
  CheckSchema(schema, root, record, "$", &problems);
  for (const auto& p : problems) ADD_FAILURE() << location << ": " << p;
}

nlohmann::json Properties(const std::string& location) {
  return Load(location).first["properties"];
}

struct SceneRecords : ::testing::Test {
  static SyntheticSceneOptions SceneOptions() {
    SyntheticSceneOptions o;
    o.num_points = 400;
    o.outlier_ratio = 0.2;
    o.seed = 5;
    return o;
  }
  SyntheticScene scene = MakeSyntheticScene(SceneOptions());
  PoseResult estimate =
      EstimateRelativePose(scene.camera0, scene.camera1, scene.matches, RelativePoseOptions());
  std::vector<int> inliers = [this] {
    std::vector<int> idx;
    for (size_t i = 0; i < estimate.inliers.size(); ++i)
      if (estimate.inliers[i]) idx.push_back(static_cast<int>(i));
    return idx;
  }();
  NormalizedMatches normalized =
      NormalizeMatches(scene.camera0, scene.camera1, scene.matches.x0, scene.matches.x1);
};

TEST_F(SceneRecords, SceneAndPoseRecordsConform) {
  nlohmann::json j = SceneToJson(scene, SceneOptions());
  StampCommandJson("synth", &j);
  ExpectRecordConforms("synth.json", j, true);
  ASSERT_EQ(estimate.status, PoseStatus::kOk);
  nlohmann::json solve = PoseResultToJson(estimate, scene.gt_cam1_from_cam0);
  EXPECT_LT(solve["errors"]["pose_deg"].get<double>(), 1.0);
  ExpectRecordConforms("solve.json", solve);
  StampCommandJson("solve", &solve);
  ExpectRecordConforms("solve.json", solve, true);
  ExpectRecordConforms("pose.json#/properties/errors",
                       PoseErrorsToJson(scene.gt_cam1_from_cam0, estimate.cam1_from_cam0));
  // A failed result still has every required key, and a miss of 180 deg.
  const nlohmann::json failed = PoseResultToJson(PoseResult(), scene.gt_cam1_from_cam0);
  ExpectRecordConforms("solve.json", failed);
  EXPECT_EQ(failed["errors"]["pose_deg"], 180.0);
}

// `twoview solve --model F|H --model-only` writes the ModelFit record that Python's
// find_fundamental and find_homography return, F with the pose errors of its essential matrix;
// without --model-only, the pose estimated through the model (the solve.json record).
TEST_F(SceneRecords, SolveModelWritesTheModelFitRecord) {
  testing::TempDir dir;
  nlohmann::json scene_json = SceneToJson(scene, SceneOptions());
  std::ofstream(dir / "scene.json") << scene_json.dump();
  for (const std::string model : {"F", "H"}) {
    const testing::CommandResult r = testing::RunTwoview("solve --matches " + (dir / "scene.json") +
                                                         " --model " + model + " --model-only");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ExpectRecordConforms("records.json#/$defs/ModelFit", j, true);
    EXPECT_EQ(j["model"], model);
    EXPECT_TRUE(j.contains(model) && j.contains(model + "_normalized"));
    if (model == "F") {
      EXPECT_LT(j["errors"]["rotation_deg"].get<double>(), 1.0);
      EXPECT_EQ(j["num_inliers"].get<int>() > 0.6 * scene.matches.size(), true);
    }
  }
  const ModelFitResult failed = FitTwoViewModel(TwoViewModel::kFundamental, scene.camera0,
                                                scene.camera1, Correspondences(), {});
  const nlohmann::json f = ModelFitToJson(failed);
  ExpectRecordConforms("records.json#/$defs/ModelFit", f);
  EXPECT_EQ(f["status"], "failed");
  EXPECT_FALSE(f.contains("F"));
  const testing::CommandResult bad =
      testing::RunTwoview("solve --matches " + (dir / "scene.json") + " --model G");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--model: must be E, F or H, got 'G'"), std::string::npos) << bad.err;
  const testing::CommandResult only_e =
      testing::RunTwoview("solve --matches " + (dir / "scene.json") + " --model-only");
  EXPECT_EQ(only_e.exit_code, 2);
  EXPECT_NE(only_e.err.find("--model-only: needs --model F or H"), std::string::npos) << only_e.err;
  // Through F the pose is refined and checked as through E: the solve.json record.
  const testing::CommandResult pose =
      testing::RunTwoview("solve --matches " + (dir / "scene.json") + " --model F");
  ASSERT_EQ(pose.exit_code, 0) << pose.err;
  const nlohmann::json p = nlohmann::json::parse(pose.out);
  ExpectRecordConforms("solve.json", p);
  EXPECT_EQ(p["status"], "ok");
  EXPECT_LT(p["errors"]["pose_deg"].get<double>(), 1.0);
}

TEST_F(SceneRecords, DegeneracyKeysAreThoseOfThePoseCounts) {
  const DegeneracyReport report = AnalyzeDegeneracy(normalized, inliers, estimate.cam1_from_cam0,
                                                    1.0, RelativePoseOptions().degeneracy);
  const nlohmann::json j = DegeneracyReportToJson(report);
  ExpectRecordConforms("records.json#/$defs/DegeneracyReport", j);
  for (const char* key : {"rotation_only_fraction", "homography_fraction",
                          "median_triangulation_angle_deg", "min_spread_px"}) {
    ASSERT_TRUE(estimate.counts.count(key)) << key;
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_FALSE(j["degenerate"].get<bool>());
  EXPECT_LT(j["rotation_only_fraction"].get<double>(), 0.5);
}

TEST_F(SceneRecords, PolishAndMinDepthKeysAreThoseOfTheDepthResult) {
  const nlohmann::json polish = PolishResultToJson(PolishPose(
      scene.camera0, scene.camera1, scene.matches, scene.gt_cam1_from_cam0, PolishOptions()));
  ExpectRecordConforms("records.json#/$defs/PolishResult", polish);
  EXPECT_TRUE(polish["ok"].get<bool>());
  const nlohmann::json refinement = Properties("depth.json")["pose_refinement"]["properties"];
  for (const auto& [key, v] : polish.items()) EXPECT_TRUE(refinement.contains(key)) << key;

  Correspondences kept;
  for (int i : inliers) {
    kept.x0.push_back(scene.matches.x0[i]);
    kept.x1.push_back(scene.matches.x1[i]);
  }
  const nlohmann::json dmin = MinDepthToJson(MinDepthFromMatches(
      scene.camera0, scene.camera1, estimate.cam1_from_cam0, kept, MinDepthOptions()));
  ExpectRecordConforms("records.json#/$defs/MinDepth", dmin);
  EXPECT_GT(dmin["d_min"].get<double>(), 0);
  const nlohmann::json hypotheses = Properties("depth.json")["hypotheses"]["properties"];
  for (const auto& [key, v] : dmin.items()) EXPECT_TRUE(hypotheses.contains(key)) << key;
}

TEST(Records, PipelineMaskFlowAndDepthOnTheSamplePair) {
  PosePipelineInput in;
  in.image0_path = SamplePath("rgb0.png");
  in.image1_path = SamplePath("rgb1.png");
  in.camera0 = in.camera1 = Camera::FromString(SampleIntrinsics());
  in.gt_cam1_from_cam0 = ReadPoseFile(SamplePath("T_0to1.txt"));
  PosePipelineOptions options;
  options.max_size = 320;
  PosePipelineOutput out = RunPosePipeline(in, options);
  ASSERT_EQ(out.result.status, PoseStatus::kOk) << out.result.detail;
  StampCommandJson("pose", &out.json);
  ExpectRecordConforms("pose.json", out.json, true);
  // The pipeline's JSON holds the pose record as it is.
  const nlohmann::json record = PoseResultToJson(out.result, in.gt_cam1_from_cam0);
  for (const auto& [key, v] : record.items()) EXPECT_EQ(out.json[key], v) << key;
  options.baseline = "opencv-ransac";
  nlohmann::json baseline = RunPosePipeline(in, options).json;
  StampCommandJson("pose", &baseline);
  ExpectRecordConforms("pose.json", baseline, true);

  cv::Mat image0, image1;
  cv::resize(ReadImageOrThrow(in.image0_path, "image0"), image0, {160, 120}, 0, 0, cv::INTER_AREA);
  cv::resize(ReadImageOrThrow(in.image1_path, "image1"), image1, {160, 120}, 0, 0, cv::INTER_AREA);
  const auto matcher = MakeFlowMatcher("dis");
  const FlowField flow = matcher->Compute(image0, image1);
  const FlowField backward = matcher->ComputeBackward(image0, image1);
  ExpectRecordConforms("flow.json", FlowResultToJson(matcher->Name(), matcher->Parameters(),
                                                     flow.flow.cols, flow.flow.rows));
  MaskContext ctx;
  ctx.image0 = &image0;
  ctx.image1 = &image1;
  ctx.backward = &backward;
  const MaskResult mask = ApplyMask(MaskSpec::Parse("grid:stride=8+fb"), flow, ctx);
  const nlohmann::json m = MaskResultToJson(mask, SampleFlow(flow, mask));
  ExpectRecordConforms("records.json#/$defs/MaskResult", m);
  EXPECT_EQ(m["kept_after"][0][0], "grid");
  EXPECT_EQ(m["num_matches"].get<size_t>(), m["x0"].size());

  Camera small = in.camera0;
  small.fx /= 4, small.fy /= 4, small.cx = (small.cx + 0.5) / 4 - 0.5;
  small.cy = (small.cy + 0.5) / 4 - 0.5, small.width = 160, small.height = 120;
  DepthPipelineOptions depth;
  depth.num_hypotheses = 8;
  depth.refine_pose = "rotation";
  const DepthPipelineOutput d =
      RunDepthPipeline(image0, image1, small, small, *in.gt_cam1_from_cam0, depth);
  ASSERT_TRUE(d.ok) << d.detail;
  const nlohmann::json dj = DepthResultToJson(d);
  ExpectRecordConforms("depth.json", dj);
  EXPECT_EQ(dj["hypotheses"]["num"], 8);
  EXPECT_EQ(dj["pose_refinement"]["mode"], "rotation");

  DepthEvalOptions eval;
  eval.focal_baseline = 8.0;
  cv::Mat gt = d.depth.depth * 1.2;
  ExpectRecordConforms(
      "eval-depth.json",
      DepthEvaluationJson(d.depth.depth.ptr<float>(), gt.ptr<float>(), gt.cols, gt.rows, eval));
}

TEST(Records, TrajectoryErrorsConform) {
  TrajectoryErrors e;
  e.num_segments = 0;
  const nlohmann::json j = TrajectoryErrorsToJson(e, TrajectoryAlignment::kSim3);
  ExpectRecordConforms("eval-trajectory.json", j);
  EXPECT_TRUE(j["t_err_percent"].is_null());
  EXPECT_EQ(j["alignment"], "7dof");
}

// A study's result line is its own keys and the pose record, unchanged.
TEST(Records, StudyLinesHoldThePoseRecord) {
  TempDir dir;
  const StudyConfig config = ParseStudyConfig(
      R"({"name": "tiny", "datasets": [{"type": "synthetic", "count": 2, "seed": 1,
          "num_points": 200}], "methods": [{"threshold_px": 1.0, "stability_resamples": 0}]})",
      "tiny.json", dir.path.string());
  const auto pairs = std::vector<std::vector<DatasetPair>>{LoadDataset(config.datasets[0], ".")};
  const auto jobs = BuildStudyJobs(config, pairs);
  ASSERT_EQ(jobs.size(), 2u);
  const nlohmann::json solve = Properties("solve.json");
  for (const StudyJob& job : jobs) {
    const nlohmann::json line = RunStudyJob(config, job);
    ASSERT_EQ(line["status"], "ok");
    const SyntheticScene s = MakeSyntheticScene(*job.pair->synthetic);
    const nlohmann::json record = PoseResultToJson(
        EstimateRelativePose(s.camera0, s.camera1, s.matches, job.method->options.estimator),
        s.gt_cam1_from_cam0);
    for (const auto& [key, v] : record.items()) {
      if (key == "timings_ms") continue;
      EXPECT_EQ(line[key], v) << key;
    }
    for (const auto& [key, v] : line.items()) {
      EXPECT_TRUE(record.contains(key) || !solve.contains(key)) << key;
    }
  }
}

}  // namespace
}  // namespace twoview::testing
