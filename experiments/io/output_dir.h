// Output folders replaced as a whole (`twoview depth --output-dir`): the files are written
// into a staging folder beside the target (".NAME.stage-PID-XXXXXX"), which then takes the
// target's place in one step (renameat2 RENAME_EXCHANGE swaps the two names atomically; the
// old content is removed afterwards). A crash at any point leaves the old or the new folder
// under NAME. Staging folders of processes that died are removed by the next run; on file
// systems without RENAME_EXCHANGE the old folder is moved aside first (".NAME.old-PID-...")
// and a next run moves it back if the crash came between the two renames.
#pragma once

#include <string>

namespace twoview {

// Throws InputError(option + " " + dir, ...) unless `dir` can become an output folder: a
// non-empty name, an existing writable parent folder, and `dir` absent or a folder.
void CheckOutputDir(const std::string& dir, const std::string& option);

class StagedDir {
 public:
  // Checks `dir` (CheckOutputDir), recovers or removes what dead runs left, creates the
  // staging folder. Throws InputError.
  StagedDir(const std::string& dir, const std::string& option);
  ~StagedDir();  // removes the staging folder unless committed
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  const std::string& path() const { return staging_; }  // write the files here
  // Puts the staging folder in the target's place and removes the old content.
  void Commit();

 private:
  std::string target_, staging_, what_;
  bool committed_ = false;
};

}  // namespace twoview
