// Writes that cannot half-happen. A regular file is written under a temporary name in its own
// folder (".NAME.tmp-PID-XXXXXX"), flushed to disk and renamed onto NAME, so a crash at any
// point leaves the old file or the new one under NAME. Temporaries left by a process that died
// (its PID no longer runs) are removed on the next write of the same NAME. A link to a regular
// file is followed: its target is replaced and the link stays.
//
// Targets that are not regular files are written in place, as `cat > target` would: "-",
// /dev/stdout, /dev/stderr and /dev/fd/N (/proc/self/fd/N) are the open descriptors; an
// existing character device or FIFO is opened for writing (a FIFO waits up to 5 s for its
// reader). Renaming over them would replace the device with a file. Every write and close is
// checked: a full device (ENOSPC) is an InputError naming the path.
#pragma once

#include <string>
#include <vector>

namespace twoview {

// Throws InputError(what, ...) unless `path` can be written: non-empty, its folder exists
// and is a folder, and `path` itself is not a folder; an in-place target (above) must be
// writable. `what` defaults to the path.
void CheckOutputFile(const std::string& path, const std::string& what = "");

// Temporary + fsync + rename (in place for the targets above). Throws InputError(what, ...) on
// any failure, leaving no file.
void AtomicWriteFile(const std::string& path, const std::string& bytes,
                     const std::string& what = "");

// Several output files of one command: Stage() writes each one's temporary at once, Commit()
// renames them all; if Commit() is never reached (an error in between), the destructor
// removes the temporaries, so a failing command leaves none of its outputs. In-place targets
// are kept in memory by Stage() and written first by Commit().
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();

  void Stage(const std::string& path, const std::string& bytes, const std::string& what = "");
  void Commit();

 private:
  struct Entry {
    std::string path, tmp, what;
    std::string bytes;  // in-place targets only
    bool in_place = false;
  };
  std::vector<Entry> entries_;
};

// Helpers shared with the folder replacement (experiments/io/output_dir.h).
// ".NAME.KIND-PID-" in the folder of `path`: the prefix of this process's temporaries.
std::string TemporaryPrefix(const std::string& path, const std::string& kind);
// Removes ".NAME.KIND-PID-*" siblings of `path` whose PID is not running (files or folders).
void RemoveStaleTemporaries(const std::string& path, const std::string& kind);
// True when a process with this id exists.
bool ProcessAlive(long pid);
// True when `path` is written in place rather than replaced (the targets above).
bool WritesInPlace(const std::string& path);

}  // namespace twoview
