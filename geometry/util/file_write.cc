#include "geometry/util/file_write.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "geometry/util/input_error.h"

namespace twoview {
namespace fs = std::filesystem;
namespace {

std::string Errno(int e) { return std::strerror(e); }

std::string FolderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// The open descriptor a path names: "-" and /dev/stdout 1, /dev/stderr 2, /dev/fd/N and
// /proc/self/fd/N N; -1 for any other path. Opening /dev/stdout anew would start at offset 0
// of a redirected file (and lose `>>`'s append), so these are written through the descriptor.
int DescriptorOf(const std::string& path) {
  if (path == "-" || path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    if (path.size() <= prefix.size() || path.size() > prefix.size() + 6 ||
        path.compare(0, prefix.size(), prefix) != 0)
      continue;
    int fd = 0;
    for (size_t i = prefix.size(); i < path.size(); ++i) {
      if (path[i] < '0' || path[i] > '9') return -1;
      fd = 10 * fd + (path[i] - '0');
    }
    return fd;
  }
  return -1;
}

// Writes all of `bytes` to `fd`; the errno of the first failure, 0 on success.
int WriteAll(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    done += static_cast<size_t>(n);
  }
  return 0;
}

// Opens an existing non-regular target for writing. A FIFO without a reader refuses a
// non-blocking open (ENXIO): retry for up to 5 s, then fail instead of blocking for ever.
int OpenInPlace(const std::string& path, const std::string& what) {
  for (int attempt = 0;; ++attempt) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd >= 0) {
      const int flags = ::fcntl(fd, F_GETFL);
      if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
      return fd;
    }
    if (errno == ENXIO && attempt < 500) {
      ::usleep(10000);
      continue;
    }
    if (errno == ENXIO) throw InputError(what, "is a FIFO that no process reads (waited 5 s)");
    throw InputError(what, "cannot open for writing (" + Errno(errno) + ")");
  }
}

void WriteInPlace(const std::string& path, const std::string& bytes, const std::string& what) {
  const int direct = DescriptorOf(path);
  int error = 0;
  if (direct >= 0) {
    if (direct == 1) std::cout.flush();
    if (direct == 2) std::cerr.flush();
    error = WriteAll(direct, bytes);
  } else {
    const int fd = OpenInPlace(path, what);
    error = WriteAll(fd, bytes);
    if (::close(fd) != 0 && !error && errno != EINTR) error = errno;
  }
  if (error) throw InputError(what, "writing failed (" + Errno(error) + ")");
}

// The file a regular target's rename must replace: a link's target, so that the link stays.
std::string RenameTarget(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
  std::error_code ec;
  const fs::path target = fs::canonical(path, ec);
  return ec ? path : target.string();
}

// Creates the temporary for `path` and writes `bytes` into it (flushed to disk).
std::string WriteTemporary(const std::string& path, const std::string& bytes,
                           const std::string& what) {
  CheckOutputFile(path, what);
  RemoveStaleTemporaries(path, "tmp");
  std::string tmpl = TemporaryPrefix(path, "tmp") + "XXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    throw InputError(what, "cannot create a file in " + FolderOf(path) + " (" + Errno(errno) + ")");
  size_t done = 0;
  int error = 0;
  while (done < bytes.size() && !error) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      error = errno;
    else
      done += static_cast<size_t>(n);
  }
  if (!error && ::fchmod(fd, 0644) != 0) error = errno;
  if (!error && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && !error) error = errno;
  if (error) {
    ::unlink(tmpl.c_str());
    throw InputError(what, "writing failed (" + Errno(error) + ")");
  }
  return tmpl;
}

void RenameInto(const std::string& tmp, const std::string& path, const std::string& what) {
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(what, "cannot move the written file into place (" + Errno(e) + ")");
  }
}

}  // namespace

bool WritesInPlace(const std::string& path) {
  if (DescriptorOf(path) >= 0) return true;
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

bool ProcessAlive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::string TemporaryPrefix(const std::string& path, const std::string& kind) {
  const fs::path p(path);
  return (p.parent_path() /
          ("." + p.filename().string() + "." + kind + "-" + std::to_string(::getpid()) + "-"))
      .string();
}

void RemoveStaleTemporaries(const std::string& path, const std::string& kind) {
  const fs::path p(path);
  const std::string prefix = "." + p.filename().string() + "." + kind + "-";
  std::error_code ec;
  fs::directory_iterator it(FolderOf(path), ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* stop = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &stop, 10);
    if (stop == name.c_str() + prefix.size() || *stop != '-' || ProcessAlive(pid)) continue;
    std::error_code remove_ec;
    fs::remove_all(it->path(), remove_ec);  // best effort: another run may race us to it
  }
}

void CheckOutputFile(const std::string& path, const std::string& what_in) {
  const std::string what = what_in.empty() ? path : what_in;
  if (path.empty()) throw InputError(what.empty() ? "output" : what, "no output file name given");
  struct stat st;
  const int direct = DescriptorOf(path);
  if (direct >= 0) {
    const int flags = ::fcntl(direct, F_GETFL);
    if (flags < 0 || (flags & O_ACCMODE) == O_RDONLY)
      throw InputError(what, "descriptor " + std::to_string(direct) + " is not open for writing");
    return;
  }
  if (WritesInPlace(path)) {
    if (::access(path.c_str(), W_OK) != 0)
      throw InputError(what, "is not writable (" + Errno(errno) + ")");
    return;
  }
  const std::string folder = FolderOf(path);
  if (::stat(folder.c_str(), &st) != 0)
    throw InputError(what, "output folder " + folder + " does not exist");
  if (!S_ISDIR(st.st_mode)) throw InputError(what, folder + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw InputError(what, "output folder " + folder + " is not writable (" + Errno(errno) + ")");
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(what, "is a folder, not a file");
}

void AtomicWriteFile(const std::string& path, const std::string& bytes,
                     const std::string& what_in) {
  const std::string what = what_in.empty() ? path : what_in;
  if (WritesInPlace(path)) {
    CheckOutputFile(path, what);
    WriteInPlace(path, bytes, what);
    return;
  }
  const std::string target = RenameTarget(path);
  RenameInto(WriteTemporary(target, bytes, what), target, what);
}

StagedFiles::~StagedFiles() {
  for (const Entry& e : entries_)
    if (!e.tmp.empty()) ::unlink(e.tmp.c_str());
}

void StagedFiles::Stage(const std::string& path, const std::string& bytes,
                        const std::string& what_in) {
  const std::string what = what_in.empty() ? path : what_in;
  for (const Entry& e : entries_)
    if (fs::path(e.path).lexically_normal() == fs::path(path).lexically_normal())
      throw InputError(what, "is also given as " + e.what + " (each output needs its own file)");
  Entry e{path, "", what};
  if (WritesInPlace(path)) {
    CheckOutputFile(path, what);
    e.in_place = true;
    e.bytes = bytes;
  } else {
    e.path = RenameTarget(path);
    e.tmp = WriteTemporary(e.path, bytes, what);
  }
  entries_.push_back(std::move(e));
}

void StagedFiles::Commit() {
  // In place first: a failing device then leaves the regular files untouched.
  for (Entry& e : entries_)
    if (e.in_place) WriteInPlace(e.path, e.bytes, e.what);
  for (Entry& e : entries_) {
    if (e.in_place) continue;
    const std::string tmp = e.tmp;
    e.tmp.clear();
    RenameInto(tmp, e.path, e.what);
  }
  entries_.clear();
}

}  // namespace twoview
