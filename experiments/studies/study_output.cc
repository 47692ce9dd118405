#include "experiments/studies/study_output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "experiments/io/result_line.h"
#include "geometry/util/file_read.h"

namespace twoview {

std::string StudyResultKey(const std::string& dataset, const std::string& pair,
                           const std::string& method) {
  return dataset + '\x1f' + pair + '\x1f' + method;
}

std::map<std::string, nlohmann::json> ReadFinishedResults(const std::string& path) {
  std::map<std::string, nlohmann::json> done;
  if (!std::filesystem::exists(path)) return done;
  std::string text = ReadFileBytes(path, "results file " + path);
  // A line without its newline was cut short by a kill during the write: drop it.
  const size_t last_newline = text.rfind('\n');
  const size_t end = last_newline == std::string::npos ? 0 : last_newline + 1;
  if (end < text.size()) {
    std::filesystem::resize_file(path, end);
    text.resize(end);
  }
  size_t start = 0;
  for (int n = 1; start < text.size(); ++n) {
    const size_t nl = text.find('\n', start);
    const std::string line = text.substr(start, nl - start);
    start = nl + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const nlohmann::json j = ParseResultLine(line, path + ":" + std::to_string(n));
    const std::string key =
        StudyResultKey(j["dataset"].get<std::string>(), j["pair"].get<std::string>(),
                       j["method"].get<std::string>());
    done[key] = j.contains("params") ? j["params"] : nlohmann::json();
  }
  return done;
}

ResultsAppender::ResultsAppender(const std::string& path, bool fsync_each)
    : path_(path), fsync_(fsync_each) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::invalid_argument("output " + path + ": cannot open for appending (" +
                                std::strerror(errno) + ")");
}

ResultsAppender::~ResultsAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsAppender::Append(const nlohmann::json& line) {
  // Invalid UTF-8 (a file name from a folder listing) is replaced, not a failed study.
  const std::string text =
      line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  // One write() for the whole line; loop only if the kernel wrote part of it (disk full).
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("writing " + path_ + " failed: " + std::strerror(errno));
    }
    written += static_cast<size_t>(n);
  }
  if (fsync_) ::fsync(fd_);
}

}  // namespace twoview
