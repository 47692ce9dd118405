#include "experiments/studies/results_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "geometry/util/input_error.h"

namespace twoview {

long FlockHolder(int fd) {
  struct stat st;
  if (::fstat(fd, &st) != 0) return -1;
  char id[64];
  std::snprintf(id, sizeof id, "%02x:%02x:%llu", major(st.st_dev), minor(st.st_dev),
                static_cast<unsigned long long>(st.st_ino));
  // Lines look like "1: FLOCK  ADVISORY  WRITE 12345 fd:01:2621441 0 EOF".
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    std::istringstream in(line);
    std::string index, kind, mode, access, dev_inode;
    long pid = -1;
    if (!(in >> index >> kind)) continue;
    if (kind == "->") in >> kind;  // a blocked waiter
    if (!(in >> mode >> access >> pid >> dev_inode)) continue;
    if (kind == "FLOCK" && dev_inode == id) return pid;
  }
  return -1;
}

ResultsLock::ResultsLock(const std::string& path) {
  const std::string what = "output " + path;
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(what, "is a folder, not a results file");
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(what,
                     std::string("cannot open the results file (") + std::strerror(errno) + ")");
  if (::fstat(fd_, &st) == 0 && !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(what, "is not a regular file");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int e = errno;
  const long holder = e == EWOULDBLOCK ? FlockHolder(fd_) : -1;
  ::close(fd_);
  fd_ = -1;
  if (e != EWOULDBLOCK)
    throw InputError(what, std::string("cannot lock the results file (") + std::strerror(e) + ")");
  throw InputError(
      what, "in use by " +
                (holder > 0 ? "PID " + std::to_string(holder) : std::string("another process")) +
                " (another study is writing it; wait for it or use another `output`)");
}

ResultsLock::~ResultsLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace twoview
