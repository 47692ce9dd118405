// One writer per results file: a study holds an advisory flock on its results file while it
// reads the finished lines and appends new ones, so a second study started on the same file
// (which would run every job again and append duplicate rows) stops with an input error
// naming the PID of the first. The lock goes away with the process, also when it is killed.
#pragma once

#include <string>

namespace twoview {

class ResultsLock {
 public:
  // Opens (creating when absent) and locks `path`. Throws InputError("--output PATH", "in use
  // by PID N ...") when another process holds the lock, or when the file cannot be opened.
  explicit ResultsLock(const std::string& path);
  ~ResultsLock();
  ResultsLock(const ResultsLock&) = delete;
  ResultsLock& operator=(const ResultsLock&) = delete;

 private:
  int fd_ = -1;
};

// The PID holding a flock on the file open as `fd` (from /proc/locks), or -1 when unknown.
long FlockHolder(int fd);

}  // namespace twoview
