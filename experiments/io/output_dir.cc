#include "experiments/io/output_dir.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "geometry/util/file_write.h"
#include "geometry/util/input_error.h"

namespace twoview {
namespace fs = std::filesystem;
namespace {

std::string Errno(int e) { return std::strerror(e); }

// Absolute, normalized, without a trailing slash (so that "out/" and "out" are one target).
std::string Normalize(const std::string& dir) {
  fs::path p = fs::absolute(fs::path(dir)).lexically_normal();
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p.string();
}

bool Exchange(const std::string& a, const std::string& b) {
#ifdef SYS_renameat2
  constexpr unsigned kRenameExchange = 1u << 1;  // RENAME_EXCHANGE of <linux/fs.h>
  return ::syscall(SYS_renameat2, AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), kRenameExchange) == 0;
#else
  errno = ENOSYS;
  return false;
#endif
}

// A crash of the fallback path between its two renames leaves the target missing and the old
// folder under ".NAME.old-PID-..."; put it back before anything else.
void RecoverMovedAside(const std::string& target) {
  if (fs::exists(fs::symlink_status(target))) return;
  const fs::path t(target);
  const std::string prefix = "." + t.filename().string() + ".old-";
  std::error_code ec;
  for (fs::directory_iterator it(t.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (ProcessAlive(pid)) continue;
    if (::rename(it->path().c_str(), target.c_str()) == 0) return;
  }
}

}  // namespace

void CheckOutputDir(const std::string& dir, const std::string& option) {
  const std::string what = option + " " + dir;
  if (dir.empty()) throw InputError(option, "no output folder given");
  const std::string target = Normalize(dir);
  const std::string parent = fs::path(target).parent_path().string();
  if (target == fs::path(target).root_path().string())
    throw InputError(what, "cannot replace the root folder");
  struct stat st;
  if (::stat(parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw InputError(what, "parent folder " + parent + " does not exist");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw InputError(what, "parent folder " + parent + " is not writable (" + Errno(errno) + ")");
  if (::lstat(target.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    throw InputError(what, "exists and is not a folder (it is left as it is)");
}

StagedDir::StagedDir(const std::string& dir, const std::string& option)
    : what_(option + " " + dir) {
  CheckOutputDir(dir, option);
  target_ = Normalize(dir);
  RecoverMovedAside(target_);
  RemoveStaleTemporaries(target_, "stage");
  RemoveStaleTemporaries(target_, "old");
  std::string tmpl = TemporaryPrefix(target_, "stage") + "XXXXXX";
  if (!::mkdtemp(tmpl.data()))
    throw InputError(what_, "cannot create a folder beside it (" + Errno(errno) + ")");
  staging_ = tmpl;
}

StagedDir::~StagedDir() {
  if (committed_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDir::Commit() {
  ::chmod(staging_.c_str(), 0755);  // mkdtemp makes it 0700
  struct stat st;
  if (::lstat(target_.c_str(), &st) != 0) {
    if (::rename(staging_.c_str(), target_.c_str()) != 0)
      throw InputError(what_, "cannot move the new folder into place (" + Errno(errno) + ")");
    committed_ = true;
    return;
  }
  if (!S_ISDIR(st.st_mode))
    throw InputError(what_, "exists and is not a folder (it is left as it is)");
  if (Exchange(staging_, target_)) {
    committed_ = true;  // staging_ now holds the old folder
    std::error_code ec;
    fs::remove_all(staging_, ec);
    return;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
    throw InputError(what_, "cannot replace the folder (" + Errno(errno) + ")");
  // No RENAME_EXCHANGE here: move the old folder aside, the new one in (see the header).
  std::string aside = TemporaryPrefix(target_, "old") + "XXXXXX";
  if (!::mkdtemp(aside.data()))
    throw InputError(what_, "cannot move the old folder aside (" + Errno(errno) + ")");
  ::rmdir(aside.c_str());
  if (::rename(target_.c_str(), aside.c_str()) != 0)
    throw InputError(what_, "cannot move the old folder aside (" + Errno(errno) + ")");
  if (::rename(staging_.c_str(), target_.c_str()) != 0) {
    const int e = errno;
    ::rename(aside.c_str(), target_.c_str());
    throw InputError(what_, "cannot move the new folder into place (" + Errno(e) + ")");
  }
  committed_ = true;
  std::error_code ec;
  fs::remove_all(aside, ec);
}

}  // namespace twoview
