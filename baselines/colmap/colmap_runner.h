// Drives the `colmap` command-line program (Debian's COLMAP 3.8, CPU only) in a temporary
// workspace: a folder with images/, database.db and colmap.log, removed afterwards.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace twoview {

// Full path of `colmap` found on PATH; throws std::invalid_argument naming the Debian package
// when it is missing (the COLMAP baselines never fall back silently).
std::string FindColmapOrThrow(const std::string& baseline = "colmap-two-view");

// `--random_seed` value for a 64-bit seed (COLMAP parses an int).
std::string ColmapSeedArg(uint64_t seed);

class ColmapWorkspace {
 public:
  // Creates a fresh folder under the system temporary directory; `baseline` names the caller
  // in the error when colmap is missing.
  explicit ColmapWorkspace(const std::string& baseline = "colmap-two-view");
  ~ColmapWorkspace();  // removes it (and everything in it)
  ColmapWorkspace(const ColmapWorkspace&) = delete;
  ColmapWorkspace& operator=(const ColmapWorkspace&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path images() const { return dir_ / "images"; }
  std::filesystem::path database() const { return dir_ / "database.db"; }
  std::filesystem::path log() const { return dir_ / "colmap.log"; }

  // Runs `colmap <args...>` with stdout and stderr appended to log(); returns the exit code
  // (-1 when killed by a signal).
  int Run(const std::vector<std::string>& args) const;
  // Same, but throws std::runtime_error with the command and the log's tail on failure.
  void RunOrThrow(const std::vector<std::string>& args) const;
  // The last `max_lines` lines of the log, for error messages.
  std::string LogTail(int max_lines = 15) const;

 private:
  std::filesystem::path dir_;
  std::string colmap_;
};

}  // namespace twoview
