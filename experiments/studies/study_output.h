// The results file of a study: one JSON line per (dataset, pair, method), appended so that an
// interrupted study keeps every finished line and a rerun skips them (resume).
#pragma once

#include <map>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

namespace twoview {

// Key of a result line: dataset, pair and method joined by '\x1f'.
std::string StudyResultKey(const std::string& dataset, const std::string& pair,
                           const std::string& method);

// Reads the finished keys of an existing results file with each line's "params" (to detect a
// changed method under the same name). A last line without its newline (a write cut short)
// is removed from the file. Other malformed lines throw std::invalid_argument naming the line.
// A missing file gives an empty map.
std::map<std::string, nlohmann::json> ReadFinishedResults(const std::string& path);

// Appends lines with one write() each on an O_APPEND descriptor under a mutex, so concurrent
// workers (and concurrent processes writing the same file) never interleave partial lines.
class ResultsAppender {
 public:
  explicit ResultsAppender(const std::string& path, bool fsync_each = false);
  ~ResultsAppender();
  ResultsAppender(const ResultsAppender&) = delete;
  ResultsAppender& operator=(const ResultsAppender&) = delete;

  // Writes line.dump() + '\n'. Throws std::runtime_error when the write fails.
  void Append(const nlohmann::json& line);

 private:
  std::string path_;
  int fd_ = -1;
  bool fsync_ = false;
  std::mutex mutex_;
};

}  // namespace twoview
