// The malformed-input corpus walked by tests/cli/test_malformed_corpus.cc: for every reader
// of untrusted input behind a `twoview` command, files that are empty, truncated, corrupt,
// of absurd size, of the wrong type or a folder, each with the command line that reads it.
// Generated in memory (written to a scratch folder per case), so nothing is stored in the
// repository.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/hostile_inputs.h"

namespace twoview::testing {

struct CorpusCase {
  std::string name;   // test name: letters, digits, '_'
  std::string file;   // the malformed file's name in the case folder ("" for none)
  std::string bytes;  // its content; "<dir>" makes it a folder
  std::string args;   // the command line ("BAD" stands for the file)
  std::string token;  // stderr must contain it (the input's name)
};

namespace corpus {

inline std::string Le32(int32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
inline std::string F32(float v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

inline std::string Png(int w, int h, int type = CV_8UC3) {
  std::vector<uchar> b;
  cv::imencode(".png", cv::Mat(h, w, type, cv::Scalar::all(0)), b);
  return std::string(b.begin(), b.end());
}
inline std::string PngClaiming(uint32_t w, uint32_t h) {
  std::string b = Png(16, 16);
  const unsigned char s[8] = {uint8_t(w >> 24), uint8_t(w >> 16), uint8_t(w >> 8), uint8_t(w),
                              uint8_t(h >> 24), uint8_t(h >> 16), uint8_t(h >> 8), uint8_t(h)};
  b.replace(16, 8, reinterpret_cast<const char*>(s), 8);
  return b;
}
inline std::string Flipped(std::string b, size_t at) {
  b[at] ^= 0x5a;
  return b;
}
inline std::string Jpeg() {
  std::vector<uchar> b;
  cv::Mat m(64, 64, CV_8UC3);
  cv::randu(m, 0, 255);
  cv::imencode(".jpg", m, b);
  return std::string(b.begin(), b.end());
}
inline std::string Flo(int32_t w, int32_t h, size_t floats) {
  std::string b = F32(202021.25f) + Le32(w) + Le32(h);
  for (size_t i = 0; i < floats; ++i) b += F32(0.5f);
  return b;
}
inline std::string FloFilled(int32_t w, int32_t h, float value) {
  std::string b = F32(202021.25f) + Le32(w) + Le32(h);
  const std::string v = F32(value);
  for (int64_t i = 0; i < int64_t{2} * w * h; ++i) b += v;
  return b;
}
inline std::string NpyF4(const std::string& shape, size_t data_bytes) {
  return NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }",
                  std::string(data_bytes, '\0'));
}
inline std::string LongShape() {
  std::string s = "(";
  while (s.size() < 200000) s += "1, ";
  return s + ")";
}
inline std::string Nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

}  // namespace corpus

// Readers and the commands that reach them.
inline std::vector<CorpusCase> MalformedCorpus() {
  using namespace corpus;
  const std::string imgs = " --image0 " + SampleImage(0) + " --image1 " + SampleImage(1);
  const std::string k = " --intrinsics " + SampleK();
  std::vector<CorpusCase> c;
  const auto add = [&](const std::string& name, const std::string& file, const std::string& bytes,
                       const std::string& args, const std::string& token = "BAD") {
    c.push_back({name, file, bytes, args, token == "BAD" ? file : token});
  };
  // ------------------------------------------------------------------ images (pose, flow, depth)
  const std::string jpg = Jpeg();
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> images = {
      {"empty", {"bad.png", ""}},
      {"garbage", {"bad.png", std::string(300, 'x')}},
      {"cut_png", {"bad.png", Png(64, 64).substr(0, 60)}},
      {"crc_png", {"bad.png", Flipped(Png(64, 64), 45)}},
      {"huge_png", {"bad.png", PngClaiming(100000, 100000)}},
      {"zero_png", {"bad.png", PngClaiming(0, 5)}},
      {"wide_png", {"bad.png", PngClaiming(70000, 2)}},
      {"cut_jpg", {"bad.jpg", jpg.substr(0, 30)}},
      {"nosof_jpg", {"bad.jpg", std::string("\xff\xd8\xff\xd9", 4)}},
      {"cut_pgm", {"bad.pgm", "P5\n64 64\n255\nabc"}},
      {"huge_ppm", {"bad.ppm", "P6\n60000 60000\n255\n"}},
      {"ascii_pgm", {"bad.pgm", "P2\n2 2\n255\n1 2 3 4\n"}},
      {"maxval_pgm", {"bad.pgm", "P5\n2 2\n70000\nabcdefgh"}},
      {"bmp", {"bad.bmp", "BM" + std::string(60, '\0')}},
      {"tiny_png", {"bad.png", Png(8, 8)}},
      {"thin_png", {"bad.png", Png(400, 12)}},
      {"folder", {"bad.png", "<dir>"}},
      {"gray16_png", {"bad.png", Png(4, 4, CV_16UC1)}}};
  for (const auto& [name, fb] : images) {
    add("pose_image_" + name, fb.first, fb.second,
        "pose --image0 BAD --image1 BAD" + k + " --output existing.json");
    add("flow_image_" + name, fb.first, fb.second, "flow --image0 BAD --image1 BAD --output f.flo");
    add("depth_image_" + name, fb.first, fb.second,
        "depth --image0 BAD --image1 BAD" + k + " --pose pose.json --output-dir out");
  }
  // ------------------------------------------------------------------ flow files
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> flows = {
      {"flo_empty", {"bad.flo", ""}},
      {"flo_short", {"bad.flo", "PIEH"}},
      {"flo_magic", {"bad.flo", std::string(40, 'a')}},
      {"flo_huge", {"bad.flo", Flo(1 << 30, 1 << 30, 4)}},
      {"flo_negative", {"bad.flo", Flo(-4, 4, 32)}},
      {"flo_cut", {"bad.flo", Flo(640, 480, 100)}},
      {"flo_trailing", {"bad.flo", Flo(1, 1, 3)}},
      {"pfm_magic", {"bad.pfm", "P7\n1 1\n-1\n"}},
      {"pfm_wrap", {"bad.pfm", "PF\n2147380029 715862424\n-1.0\n" + std::string(64, '\0')}},
      {"pfm_eof", {"bad.pfm", "Pf\n3 1\n8888888888888888888888"}},
      {"pfm_zero_scale", {"bad.pfm", "PF\n1 1\n0\n" + std::string(12, '\0')}},
      {"pfm_cut", {"bad.pfm", "PF\n640 480\n-1\n" + std::string(100, '\0')}},
      {"pfm_one_channel", {"bad.pfm", "Pf\n1 1\n-1\n" + std::string(4, '\0')}},
      {"npy_f16",
       {"bad.npy", NpyBytes("{'descr': '<f16', 'fortran_order': False, 'shape': (2, 2, 2), }",
                            std::string(128, 'z'))}},
      {"npy_long",
       {"bad.npy",
        NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': " + LongShape() + ", }", "",
                 2)}},
      {"npy_shape_huge", {"bad.npy", NpyF4("(99999999999999999999, 2, 2)", 16)}},
      {"npy_shape_wrap", {"bad.npy", NpyF4("(3037000500, 3037000500, 2)", 16)}},
      {"npy_fortran",
       {"bad.npy", NpyBytes("{'descr': '<f4', 'fortran_order': True, 'shape': (1, 1, 2), }",
                            std::string(8, '\0'))}},
      {"npy_struct",
       {"bad.npy",
        NpyBytes("{'descr': [('u', '<f4')], 'fortran_order': False, 'shape': (1, 1), }", "")}},
      {"npy_cut", {"bad.npy", NpyF4("(480, 640, 2)", 100)}},
      {"npy_two_dims", {"bad.npy", NpyF4("(480, 640)", 480 * 640 * 4)}},
      {"npy_header_cut", {"bad.npy", std::string("\x93NUMPY\x01\x00\xff\x00{'descr'", 18)}},
      {"png_8bit", {"bad.png", Png(640, 480)}},
      {"png_huge", {"bad.png", PngClaiming(100000, 100000)}},
      {"flo_folder", {"bad.flo", "<dir>"}},
      {"unknown_ext", {"bad.xyz", "abc"}}};
  for (const auto& [name, fb] : flows) {
    add("flow_file_" + name, fb.first, fb.second,
        "flow" + imgs + " --matcher file:BAD --output f.flo");
    add("flow_gt_" + name, fb.first, fb.second, "flow" + imgs + " --gt BAD --output f.flo");
    add("pose_flow_" + name, fb.first, fb.second,
        "pose" + imgs + k + " --matcher file:BAD --output existing.json");
  }
  // ------------------------------------------------------------------ depth files
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> depths = {
      {"pfm_wrap", {"bad.pfm", "Pf\n2147380029 715862424\n-1.0\n" + std::string(64, '\0')}},
      {"pfm_eof", {"bad.pfm", "Pf\n3 1\n8888888888888888888888"}},
      {"pfm_garbage", {"bad.pfm", "P6\n1 1\n255\nabc"}},
      {"npy_f16",
       {"bad.npy", NpyBytes("{'descr': '<f16', 'fortran_order': False, 'shape': (2, 2), }",
                            std::string(64, 'z'))}},
      {"npy_long",
       {"bad.npy",
        NpyBytes("{'descr': '<f4', 'fortran_order': False, 'shape': " + LongShape() + ", }", "",
                 2)}},
      {"npy_stol", {"bad.npy", NpyF4("(99999999999999999999, 2)", 16)}},
      {"npy_3d", {"bad.npy", NpyF4("(2, 2, 2)", 32)}},
      {"npy_c16",
       {"bad.npy", NpyBytes("{'descr': '<c16', 'fortran_order': False, 'shape': (1, 1), }",
                            std::string(16, '\0'))}},
      {"png_color", {"bad.png", Png(4, 4)}},
      {"png_huge", {"bad.png", PngClaiming(100000, 3)}},
      {"png_empty", {"bad.png", ""}},
      {"npy_folder", {"bad.npy", "<dir>"}},
      {"unknown_ext", {"bad.exr", "abc"}}};
  for (const auto& [name, fb] : depths) {
    add("evaldepth_pred_" + name, fb.first, fb.second,
        "eval-depth --pred BAD --gt ok.pfm --output existing.json");
    add("evaldepth_gt_" + name, fb.first, fb.second,
        "eval-depth --pred ok.pfm --gt BAD --gt-format " +
            std::string(fb.first.substr(4) == "png"   ? "kitti-png"
                        : fb.first.substr(4) == "npy" ? "npy"
                                                      : "pfm") +
            " --output existing.json");
    add("depth_method_" + name, fb.first, fb.second,
        "depth" + imgs + k + " --pose pose.json --method file:BAD --output-dir out");
  }
  // ------------------------------------------------------------------ poses, scenes, trajectories
  const std::vector<std::pair<std::string, std::string>> pose_txt = {
      {"empty", ""},
      {"fifteen", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0"},
      {"word", "1 0 0 0 0 1 0 0 0 0 1 x 0 0 0 1"},
      {"scaled", "2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"},
      {"nan", "nan 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"},
      {"big", "1e999 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"},
      {"folder", "<dir>"}};
  for (const auto& [name, bytes] : pose_txt)
    add("pose_gt_" + name, "bad.txt", bytes,
        "pose" + imgs + k + " --gt-pose BAD --output existing.json");
  const std::vector<std::pair<std::string, std::string>> pose_json = {
      {"not_json", "{"},
      {"deep", Nested(100000)},
      {"no_pose", "{}"},
      {"r_shape", R"({"cam1_from_cam0": {"R": [1], "t": [1,0,0]}})"},
      {"r_strings", R"({"cam1_from_cam0": {"R": [["a","b","c"],[0,1,0],[0,0,1]], "t": [1,0,0]}})"},
      {"failed", R"({"status": "failed", "cam1_from_cam0": {}})"},
      {"zero_t", R"({"cam1_from_cam0": {"R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0,0,0]}})"},
      {"huge_number", R"({"cam1_from_cam0": {"R": [[1e999,0,0],[0,1,0],[0,0,1]], "t": [1,0,0]}})"},
      {"folder", "<dir>"}};
  for (const auto& [name, bytes] : pose_json)
    add("depth_pose_" + name, "bad.json", bytes,
        "depth" + imgs + k + " --pose BAD --output-dir out");
  const std::string cam = R"("camera0": {"fx": 500, "fy": 500, "cx": 320, "cy": 240})";
  const std::vector<std::pair<std::string, std::string>> scenes = {
      {"not_json", "[1, 2"},
      {"deep", "{\"a\": " + Nested(5000) + "}"},
      {"no_camera", R"({"x0": [], "x1": []})"},
      {"negative_focal",
       R"({"camera0": {"fx": -5, "fy": 500, "cx": 0, "cy": 0}, "x0": [], "x1": []})"},
      {"x0_object", "{" + cam + R"(, "x0": {}, "x1": []})"},
      {"lengths", "{" + cam + R"(, "x0": [[1,2]], "x1": []})"},
      {"strings", "{" + cam + R"(, "x0": [["a", 2]], "x1": [[1, 2]]})"},
      {"width_huge",
       R"({"camera0": {"fx": 5, "fy": 5, "cx": 0, "cy": 0, "width": 1e300}, "x0": [], "x1": []})"},
      {"confidence", "{" + cam + R"(, "x0": [[1,2]], "x1": [[1,2]], "confidence": [1, 2]})"},
      {"folder", "<dir>"}};
  for (const auto& [name, bytes] : scenes)
    add("solve_scene_" + name, "bad.json", bytes, "solve --matches BAD --output existing.json");
  const std::vector<std::pair<std::string, std::string>> kitti = {
      {"word", "1 0 0 0 0 1 0 0 0 0 1 x\n"},
      {"columns", "1 0 0 0 0 1 0 0 0 0 1\n"},
      {"not_rotation", "2 0 0 0 0 1 0 0 0 0 1 0\n"},
      {"order", "5 1 0 0 0 0 1 0 0 0 0 1 0\n3 1 0 0 0 0 1 0 0 0 0 1 0\n"},
      {"index_huge", "1e300 1 0 0 0 0 1 0 0 0 0 1 0\n"},
      {"empty", ""},
      {"inf", "1 0 0 1e999 0 1 0 0 0 0 1 0\n"},
      {"folder", "<dir>"}};
  for (const auto& [name, bytes] : kitti) {
    add("trajectory_gt_" + name, "bad.txt", bytes,
        "eval-trajectory --gt BAD --est ok.kitti --output existing.json");
    add("trajectory_est_" + name, "bad.txt", bytes,
        "eval-trajectory --gt ok.kitti --est BAD --output existing.json");
  }
  add("trajectory_tum_quaternion", "bad.txt", "1 0 0 0 0 0 0 2\n",
      "eval-trajectory --format tum --gt BAD --est BAD");
  // ------------------------------------------------------------------ results and study configs
  const std::string line =
      R"({"dataset":"d","pair":"p","method":"m","status":"ok","errors":{"rotation_deg":1,"translation_deg":1,"pose_deg":1}})";
  const std::vector<std::pair<std::string, std::string>> results = {
      {"not_json", "{\n"},
      {"no_keys", "{\"dataset\": \"d\"}\n"},
      {"method_array", R"({"dataset":"d","pair":"p","method":[1]})"
                       "\n"},
      {"negative_error",
       R"({"dataset":"d","pair":"p","method":"m","status":"ok","errors":{"pose_deg":-5}})"
       "\n"},
      {"error_string", R"({"dataset":"d","pair":"p","method":"m","errors":{"rotation_deg":"1"}})"
                       "\n"},
      {"deep", line.substr(0, line.size() - 1) + ",\"x\":" + Nested(1000) + "}\n"},
      {"folder", "<dir>"},
      {"status_number", R"({"dataset":"d","pair":"p","method":"m","status":1})"
                        "\n"}};
  for (const auto& [name, bytes] : results) {
    add("report_" + name, "bad.jsonl", bytes, "report BAD --output existing.json");
    add("trajectory_results_" + name, "bad.jsonl", bytes,
        "eval-trajectory --gt ok.kitti --results BAD --dataset d --method m --output "
        "existing.json");
  }
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 9; ++j) bomb += std::string(j ? ", " : "") + "*a" + std::to_string(i - 1);
    bomb += "]\n";
  }
  const std::string ds = "datasets: [{type: synthetic, count: 2, num_points: 40}]\n";
  const std::vector<std::pair<std::string, std::string>> configs = {
      {"not_yaml", "datasets: [\n"},
      {"alias_bomb", bomb + ds + "methods: [{}]\n"},
      {"deep", ds + "methods: " + Nested(3000) + "\n"},
      {"grid", ds + "methods: [{threshold_px: [1,2,3,4,5,6,7,8,9,10], seed: "
                    "[1,2,3,4,5,6,7,8,9,10], min_matches: [1,2,3,4,5,6,7,8,9,10], min_inliers: "
                    "[1,2,3,4,5,6,7,8,9,10], max_iterations: [1,2,3,4,5,6,7,8,9,10]}]\n"},
      {"unknown_key", ds + "methods: [{thresold_px: 1}]\n"},
      {"seed", ds + "methods: [{seed: -1}]\n"},
      {"focal", "datasets: [{type: synthetic, focal: -1}]\nmethods: [{}]\n"},
      {"outliers", "datasets: [{type: synthetic, outlier_ratio: 2}]\nmethods: [{}]\n"},
      {"points", "datasets: [{type: synthetic, num_points: 2000000000}]\nmethods: [{}]\n"},
      {"dataset_type", "datasets: [{type: nope}]\nmethods: [{}]\n"},
      {"no_path", "datasets: [{type: pairs}]\nmethods: [{}]\n"},
      {"pairs_list", "datasets: [{type: pairs, path: list.txt}]\nmethods: [{}]\n"},
      {"generic_list", "datasets: [{type: list, path: list.txt}]\nmethods: [{}]\n"},
      {"list_folder", "datasets: [{type: list, path: .}]\nmethods: [{}]\n"},
      {"tum",
       "datasets: [{type: tum, path: ., intrinsics: fr1, groundtruth: list.txt, rgb: "
       "list.txt}]\nmethods: [{}]\n"},
      {"kitti",
       "datasets: [{type: kitti, path: ., poses: list.txt, calib: list.txt}]\nmethods: [{}]\n"},
      {"strecha", "datasets: [{type: strecha, path: nowhere}]\nmethods: [{}]\n"},
      {"methods_scalar", ds + "methods: 3\n"},
      {"name_list", ds + "methods: [{name: [a, b]}]\n"},
      {"folder", "<dir>"},
      {"matcher", ds + "methods: [{matcher: nope}]\n"},
      {"max_size", ds + "methods: [{max_size: -3}]\n"}};
  for (const auto& [name, bytes] : configs)
    add("study_config_" + name, "bad.yaml", bytes, "study --config BAD -o r.jsonl --quiet",
        name == "folder" || name == "not_yaml" || name == "alias_bomb" || name == "deep" ||
                name == "grid"
            ? "bad.yaml"
            : "");
  add("study_output_folder", "r.jsonl", "<dir>", "study --config ok.yaml -o BAD --quiet");
  add("study_results_malformed", "r.jsonl", "{\"dataset\":\n",
      "study --config ok.yaml -o BAD --quiet");
  add("study_shard", "", "", "study --config ok.yaml -o r.jsonl --shard 3/2", "--shard");
  // ------------------------------------------------------------------ outputs and options
  add("flow_output_nodir", "", "", "flow" + imgs + " --output nodir/f.flo", "nodir/f.flo");
  add("flow_backward_nodir", "", "",
      "flow" + imgs + " --output existing.flo --backward nodir/b.flo", "nodir/b.flo");
  add("flow_visualize_nodir", "", "",
      "flow" + imgs + " --output existing.flo --visualize nodir/v.png", "nodir/v.png");
  add("flow_output_folder", "o.flo", "<dir>", "flow" + imgs + " --output BAD");
  add("depth_output_file", "", "",
      "depth" + imgs + k + " --pose pose.json --output-dir existing.json", "existing.json");
  add("depth_output_proc", "", "",
      "depth" + imgs + k + " --pose pose.json --output-dir /proc/twoview_out", "/proc/twoview_out");
  add("depth_max_size", "", "",
      "depth" + imgs + k + " --pose pose.json --max-size 4 --output-dir out", "--max-size 4");
  add("pose_max_size", "", "", "pose" + imgs + k + " --max-size 1 --output existing.json",
      "--max-size 1");
  add("synth_points", "", "", "synth --num-points 2000000000 --output existing.json",
      "--num-points");
  add("synth_seed", "", "", "synth --seed -1 --output existing.json", "--seed");
  add("pose_seed", "", "", "pose" + imgs + k + " --seed -1 --output existing.json", "--seed");
  add("pose_intrinsics", "", "", "pose" + imgs + " --intrinsics 1,2,x,4 --output existing.json",
      "--intrinsics");
  add("pose_output_nodir", "", "", "pose" + imgs + k + " --output nodir/p.json", "nodir/p.json");
  add("evaltraj_write_est", "", "",
      "eval-trajectory --format tum --gt gt.tum --est far.tum --write-est w.tum", "max_dt");
  add("flow_gt_unknown", "nan.flo", FloFilled(640, 480, 1e10f),
      "flow" + imgs + " --gt BAD --output f.flo");
  return c;
}

}  // namespace twoview::testing
