// Files for the hostile-input tests (tests/cli/test_cli_hardening_*.cc and the malformed
// corpus): small images, pose and study files, and a snapshot of a folder to check that a
// failing command leaves no output and touches no existing file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/cli_run_limited.h"
#include "tests/support/file_test_util.h"

namespace twoview::testing {

inline std::string SampleImage(int k) {
  return std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/rgb" + std::to_string(k) + ".png";
}

inline std::string SampleK() {
  std::string k =
      ReadBytes(std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/intrinsics.txt");
  while (!k.empty() && (k.back() == '\n' || k.back() == ' ')) k.pop_back();
  return k;
}

// A textured width x height PNG (noise, so every matcher finds something to match).
inline void WriteNoiseImage(const std::string& path, int width, int height, int seed = 1) {
  cv::Mat m(height, width, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 255);
  cv::imwrite(path, m);
}

// `twoview pose`-style result with an identity rotation and t = (1, 0, 0).
inline void WritePoseJson(const std::string& path) {
  WriteBytes(
      path,
      R"({"status": "ok", "cam1_from_cam0": {"R": [[1,0,0],[0,1,0],[0,0,1]], "t": [1,0,0]}})");
}

// Relative path -> bytes of every file below `dir` (folders as "<dir>").
inline std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> s;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string rel = std::filesystem::relative(e.path(), dir).string();
    // Devices and FIFOs are recorded by their type: reading a FIFO would block.
    s[rel] = e.is_directory()        ? "<dir>"
             : e.is_fifo()           ? "<fifo>"
             : e.is_character_file() ? "<character device>"
                                     : ReadBytes(e.path().string());
  }
  return s;
}

// A description of how `after` differs from `before` ("" when equal).
inline std::string SnapshotDiff(const std::map<std::string, std::string>& before,
                                const std::map<std::string, std::string>& after) {
  std::string d;
  for (const auto& [k, v] : after) {
    const auto it = before.find(k);
    if (it == before.end())
      d += "new: " + k + "; ";
    else if (it->second != v)
      d += "changed: " + k + "; ";
  }
  for (const auto& [k, v] : before)
    if (!after.count(k)) d += "removed: " + k + "; ";
  return d;
}

}  // namespace twoview::testing
