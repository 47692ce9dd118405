#include "baselines/colmap/colmap_runner.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace twoview {
namespace fs = std::filesystem;

std::string FindColmapOrThrow(const std::string& baseline) {
  const char* path_env = std::getenv("PATH");
  std::stringstream dirs(path_env ? path_env : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / "colmap";
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate))
      return candidate.string();
  }
  throw std::invalid_argument(
      baseline + " needs the 'colmap' program (Debian package colmap); it is not on PATH");
}

std::string ColmapSeedArg(uint64_t seed) { return std::to_string(seed % 2147483647ULL); }

ColmapWorkspace::ColmapWorkspace(const std::string& baseline)
    : colmap_(FindColmapOrThrow(baseline)) {
  std::random_device rd;
  const fs::path base = fs::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path candidate =
        base / ("twoview-colmap-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    std::error_code ec;
    if (fs::create_directory(candidate, ec)) {
      dir_ = candidate;
      fs::create_directory(images());
      return;
    }
  }
  throw std::runtime_error("cannot create a COLMAP workspace under " + base.string());
}

ColmapWorkspace::~ColmapWorkspace() {
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
}

int ColmapWorkspace::Run(const std::vector<std::string>& args) const {
  {
    std::ofstream log_file(log(), std::ios::app);
    log_file << "$ colmap";
    for (const auto& a : args) log_file << ' ' << a;
    log_file << '\n';
  }
  std::vector<std::string> argv_storage;
  argv_storage.push_back(colmap_);
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  // posix_spawn avoids a shell: no quoting problems with workspace paths.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log().c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, colmap_.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) throw std::runtime_error("cannot start " + colmap_ + ": " + std::strerror(err));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waitpid failed for colmap");
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void ColmapWorkspace::RunOrThrow(const std::vector<std::string>& args) const {
  const int rc = Run(args);
  if (rc != 0) {
    throw std::runtime_error("colmap " + (args.empty() ? std::string() : args[0]) +
                             " failed (exit " + std::to_string(rc) + "); log tail:\n" + LogTail());
  }
}

std::string ColmapWorkspace::LogTail(int max_lines) const {
  std::ifstream in(log());
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    lines.push_back(line);
    if (static_cast<int>(lines.size()) > max_lines) lines.pop_front();
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

}  // namespace twoview
