// Runs the twoview binary as a hostile-input test needs: in a given folder, with a wall-clock
// limit (a hang ends as exit 124, a failure) and, outside sanitizer builds, a 4 GiB address
// space limit (runaway allocation ends as an error instead of taking the machine).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace twoview::testing {

struct LimitedRun {
  int exit_code = -1;  // 124: timed out; 128 + N: killed by signal N
  std::string out, err;
  int StderrLines() const {
    int n = 0;
    for (char c : err) n += c == '\n';
    return n;
  }
};

inline bool SanitizerBuild() {
#if defined(__SANITIZE_ADDRESS__) || defined(TWOVIEW_SANITIZE)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// `args` is shell text (quote paths with ShellQuote when needed). `prefix` goes before the
// binary (e.g. an strace command line).
inline LimitedRun RunTwoviewIn(const std::string& cwd, const std::string& args, int seconds = 60,
                               const std::string& prefix = "") {
  char tmpl[] = "/tmp/twoview_run_XXXXXX";
  const std::string io = ::mkdtemp(tmpl);
  const std::string limit = SanitizerBuild() ? "" : "ulimit -v 4194304; ";
  const std::string script = "cd " + ShellQuote(cwd) + " && " + limit + "exec timeout -k 5 " +
                             std::to_string(seconds) + " " + prefix + " " +
                             std::string(TWOVIEW_BINARY) + " " + args + " >" + io + "/out 2>" + io +
                             "/err";
  const int status = std::system(("bash -c " + ShellQuote(script)).c_str());
  LimitedRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream out(io + "/out"), err(io + "/err");
  std::stringstream so, se;
  so << out.rdbuf();
  se << err.rdbuf();
  r.out = so.str();
  r.err = se.str();
  std::filesystem::remove_all(io);
  return r;
}

}  // namespace twoview::testing
