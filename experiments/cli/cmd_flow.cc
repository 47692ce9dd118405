// twoview flow: dense flow of two images with any flow matcher, written in any supported
// format, with a Middlebury colour-wheel picture and, given a ground truth, its accuracy.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "experiments/cli/command.h"
#include "experiments/cli/common.h"
#include "experiments/cli/progress.h"
#include "experiments/io/command_json.h"
#include "experiments/io/match_records.h"
#include "experiments/io/pose_json.h"
#include "experiments/pipelines/pair_geometry.h"
#include "experiments/pipelines/pose_pipeline.h"
#include "geometry/util/file_write.h"
#include "geometry/util/input_error.h"
#include "geometry/util/timer.h"
#include "learned/flow/flow_io.h"
#include "learned/flow/flow_matcher.h"
#include "learned/flow/flow_metrics.h"
#include "learned/flow/flow_picture.h"
#include "learned/flow/flow_sampling.h"
#include "learned/masks/learned_confidence.h"
#include "learned/matching/min_image_size.h"

namespace twoview::cli {
namespace {

struct FlowArgs {
  std::string image0, image1, matcher = "dis", output, visualize, gt, confidence, backward, json;
  std::string confidence_model;
  double max_flow = 0;
  Progress progress;
};

std::string Lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && Lower(s.substr(s.size() - suffix.size())) == suffix;
}

void CheckExtension(const std::string& path, const std::string& option,
                    std::initializer_list<const char*> exts) {
  if (path.empty()) return;
  std::string list;
  for (const char* e : exts) {
    if (EndsWith(path, e)) return;
    list += std::string(list.empty() ? "" : ", ") + e;
  }
  throw std::invalid_argument(option + " " + path + ": unsupported extension (use " + list + ")");
}

// Flow to image 1 resized by 1/(sx, sy) -> flow to image 1 itself: x1 = sx (x0 + u + 0.5) - 0.5.
void ToImage1Pixels(double sx, double sy, cv::Mat* flow) {
  for (int y = 0; y < flow->rows; ++y)
    for (int x = 0; x < flow->cols; ++x) {
      cv::Vec2f& f = flow->at<cv::Vec2f>(y, x);
      f[0] = float(sx * (x + f[0] + 0.5) - 0.5 - x);
      f[1] = float(sy * (y + f[1] + 0.5) - 0.5 - y);
    }
}

nlohmann::json StatsJson(const FlowErrorStats& s) {
  return {{"epe", s.epe},
          {"over1_pct", s.over1_pct},
          {"over3_pct", s.over3_pct},
          {"num_evaluated", s.num_evaluated},
          {"num_gt_valid", s.num_gt_valid},
          {"coverage", s.coverage()}};
}

// Every output name is checked before any work, so a bad one leaves no file behind.
void CheckFlowOutputs(const FlowArgs& a) {
  CheckExtension(a.output, "--output", {".flo", ".pfm", ".png", ".npy"});
  CheckExtension(a.backward, "--backward", {".flo", ".pfm", ".png", ".npy"});
  CheckExtension(a.visualize, "--visualize", {".png", ".jpg", ".jpeg", ".ppm", ".bmp"});
  CheckExtension(a.confidence, "--confidence", {".pfm", ".npy"});
  const std::pair<const std::string*, const char*> named_outputs[] = {
      {&a.output, "--output"},
      {&a.backward, "--backward"},
      {&a.visualize, "--visualize"},
      {&a.confidence, "--confidence"},
      {&a.json, "--json"}};
  for (const auto& [path, option] : named_outputs)
    if (!path->empty()) CheckOutputFile(*path, std::string(option) + " " + *path);
}

// The --gt flow, of image 0's size and with at least one known pixel (empty when not given).
cv::Mat ReadGroundTruthFlow(const FlowArgs& a, const cv::Size& size) {
  if (a.gt.empty()) return cv::Mat();
  const cv::Mat gt = ReadFlowFile(a.gt);
  if (gt.size() != size) {
    throw std::invalid_argument("--gt " + a.gt + ": flow is " + std::to_string(gt.cols) + "x" +
                                std::to_string(gt.rows) + " but the images are " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  if (CountKnownFlowPixels(gt) == 0)
    throw InputError("--gt " + a.gt, "the ground-truth flow has no valid pixel");
  return gt;
}

nlohmann::json ForwardBackwardJson(const cv::Mat& forward, const cv::Mat& backward) {
  const cv::Mat fb = ForwardBackwardError(forward, backward);
  cv::Mat known = fb == fb;  // not NaN
  cv::Mat under1 = (fb < 1.0f) & known;
  const int n = cv::countNonZero(known);
  return {{"mean_error_px", n ? cv::mean(fb, known)[0] : 0.0},
          {"consistent_1px_pct", n ? 100.0 * cv::countNonZero(under1) / n : 0.0},
          {"known_pct", 100.0 * n / double(fb.total())}};
}

// Every output is staged first and all are renamed together: a failure writes none.
void WriteFlowOutputs(const FlowArgs& a, const FlowField& flow, const FlowField& backward,
                      const std::vector<uchar>& picture, nlohmann::json* out) {
  a.progress("writing " + a.output);
  StagedFiles outputs;
  outputs.Stage(a.output, EncodeFlowFile(a.output, flow.flow), "--output " + a.output);
  (*out)["output"] = a.output;
  if (!a.backward.empty()) {
    outputs.Stage(a.backward, EncodeFlowFile(a.backward, backward.flow),
                  "--backward " + a.backward);
    (*out)["backward"] = a.backward;
  }
  if (!a.visualize.empty()) {
    outputs.Stage(a.visualize, std::string(picture.begin(), picture.end()),
                  "--visualize " + a.visualize);
    (*out)["visualize"] = a.visualize;
  }
  if (!a.confidence.empty()) {
    if (flow.confidence.empty()) {
      std::cerr << "twoview flow: matcher " << a.matcher
                << " gives no confidence; --confidence not written\n";
    } else {
      outputs.Stage(a.confidence, EncodeConfidenceFile(a.confidence, flow.confidence),
                    "--confidence " + a.confidence);
      (*out)["confidence"] = a.confidence;
    }
  }
  StampCommandJson("flow", out);
  if (!a.json.empty()) outputs.Stage(a.json, out->dump(2) + "\n", "--json " + a.json);
  outputs.Commit();
  if (a.json.empty()) AtomicWriteFile("-", out->dump(2) + "\n", "standard output");
}

int RunFlow(const FlowArgs& a) {
  CheckFlowOutputs(a);
  const cv::Mat image0 = ReadImageOrThrow(a.image0, "--image0");
  const cv::Mat input1 = ReadImageOrThrow(a.image1, "--image1");
  CheckPairImageSides(image0, input1, {"--image0 " + a.image0, "--image1 " + a.image1}, a.matcher);
  // Images of different sizes: the flow runs on image 1 resized to image 0's size and is
  // mapped back to image 1's own pixels (per axis, pixel centres kept).
  const bool resized = input1.size() != image0.size();
  if (resized && !a.backward.empty())
    throw std::invalid_argument("--backward " + a.backward + ": needs images of one size");
  if (resized && !a.confidence_model.empty())
    throw std::invalid_argument("--confidence-model " + a.confidence_model +
                                ": needs images of one size");
  cv::Mat image1 = input1;
  if (resized) cv::resize(input1, image1, image0.size(), 0, 0, cv::INTER_AREA);
  const cv::Mat gt = ReadGroundTruthFlow(a, image0.size());
  auto matcher = MakeFlowMatcher(a.matcher);
  nlohmann::json out =
      FlowResultToJson(matcher->Name(), matcher->Parameters(), image0.cols, image0.rows);
  a.progress("flow " + matcher->Name() + " on " + std::to_string(image0.cols) + "x" +
             std::to_string(image0.rows) +
             (resized ? " (image 1 resized from " + std::to_string(input1.cols) + "x" +
                            std::to_string(input1.rows) + ")"
                      : ""));
  Stopwatch t0;
  FlowField flow = matcher->Compute(image0, image1);
  out["timings_ms"]["flow"] = t0.ElapsedMs();
  if (flow.flow.size() != image0.size() || flow.flow.type() != CV_32FC2) {
    throw std::runtime_error("matcher " + a.matcher + " returned a flow of the wrong size");
  }
  if (resized)
    ToImage1Pixels(double(input1.cols) / image0.cols, double(input1.rows) / image0.rows,
                   &flow.flow);
  out["image1_size"] = {input1.cols, input1.rows};
  // The same `images` object as pose and depth.
  out["images"] = {{"image0", a.image0},
                   {"image1", a.image1},
                   {"width", image0.cols},
                   {"height", image0.rows},
                   {"input_size1", {input1.cols, input1.rows}}};
  FlowField backward;
  if (!a.backward.empty() || !a.confidence_model.empty()) {
    t0.Restart();
    backward = matcher->ComputeBackward(image0, image1);
    out["timings_ms"]["backward_flow"] = t0.ElapsedMs();
    out["forward_backward"] = ForwardBackwardJson(flow.flow, backward.flow);
  }
  if (!a.confidence_model.empty()) {
    const std::string model =
        a.confidence_model == "default" ? DefaultConfidenceModelPath() : a.confidence_model;
    t0.Restart();
    flow.confidence = PredictFlowConfidence(model, image0, image1, flow.flow, backward.flow);
    out["timings_ms"]["confidence"] = t0.ElapsedMs();
    out["confidence_model"] = model;
  }
  std::vector<uchar> picture;
  if (!a.visualize.empty()) {
    const std::string ext = a.visualize.substr(a.visualize.find_last_of('.'));
    const double saturation = FlowSaturation(flow.flow, a.max_flow);
    out["visualize_saturation_px"] = saturation;
    if (!cv::imencode(ext, FlowPictureWithLegend(flow.flow, saturation), picture)) {
      throw std::runtime_error("--visualize " + a.visualize + ": encoding failed");
    }
  }
  if (!gt.empty()) out["gt"] = StatsJson(CompareFlow(flow.flow, gt));

  WriteFlowOutputs(a, flow, backward, picture, &out);
  return 0;
}

std::function<int()> SetupFlow(CLI::App& app) {
  auto a = std::make_shared<FlowArgs>();
  app.footer(MatchersHelp());
  app.add_option("--image0", a->image0, "first image")->required();
  app.add_option("--image1", a->image1,
                 "second image (another size: resized to image 0's for the flow)")
      ->required();
  app.add_option("--matcher", a->matcher,
                 "dis|dis-fast|dis-ultrafast|deepflow|rlof|pcaflow|farneback|file:PATH|"
                 "torchscript:MODEL.pt (docs/matchers.md)")
      ->capture_default_str();
  app.add_option("--output", a->output, "flow file: .flo, .pfm, .png (KITTI 16-bit) or .npy")
      ->required();
  app.add_option(
      "--visualize", a->visualize,
      "Middlebury colour-coded picture (.png/.jpg) with a colour-wheel legend and its saturation");
  app.add_option("--json", a->json, "result JSON file (stdout when absent)");
  a->progress.AddFlag(app);
  app.add_option("--max-flow", a->max_flow,
                 "flow magnitude of full saturation in the picture (default: largest)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--gt", a->gt, "ground-truth flow (.flo/.pfm/.png/.npy): report EPE");
  app.add_option("--confidence", a->confidence,
                 "write the matcher's confidence map (.pfm/.npy), when it has one");
  app.add_option("--confidence-model", a->confidence_model,
                 "predict the confidence with this learned model (TorchScript; 'default' = "
                 "the shipped data/models/confidence_dis.pt; docs/learned.md): it replaces "
                 "the matcher's and is what --confidence writes");
  app.add_option("--backward", a->backward,
                 "also compute the backward flow (image 1 -> 0) into this file; the JSON "
                 "then reports the forward-backward consistency");
  return [a]() { return RunFlow(*a); };
}

TWOVIEW_REGISTER(Commands(),
                 (CommandEntry{"flow",
                               "dense optical flow of two images (write, visualize, evaluate)",
                               SetupFlow}))

}  // namespace
}  // namespace twoview::cli
