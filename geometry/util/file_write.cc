#include "geometry/util/file_write.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "geometry/util/input_error.h"

namespace twoview {
namespace fs = std::filesystem;
namespace {

std::string Errno(int e) { return std::strerror(e); }

std::string FolderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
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
  RenameInto(WriteTemporary(path, bytes, what), path, what);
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
  entries_.push_back({path, "", what});
  entries_.back().tmp = WriteTemporary(path, bytes, what);
}

void StagedFiles::Commit() {
  for (Entry& e : entries_) {
    const std::string tmp = e.tmp;
    e.tmp.clear();
    RenameInto(tmp, e.path, e.what);
  }
  entries_.clear();
}

}  // namespace twoview
