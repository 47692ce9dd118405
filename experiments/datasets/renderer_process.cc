#include "experiments/datasets/renderer_process.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "geometry/util/input_error.h"

extern char** environ;

#ifndef TWOVIEW_RENDERER_SCRIPT
#define TWOVIEW_RENDERER_SCRIPT "learned/confidence/render_dataset.py"
#endif

namespace twoview::datasets {

std::string RendererScript(const std::string& what) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("TWOVIEW_RENDERER");
  if (env && *env) {
    if (!fs::is_regular_file(env))
      throw InputError(what, std::string("TWOVIEW_RENDERER=") + env + " is not a file");
    return env;
  }
  // An installed library finds the renderer in PREFIX/share/twoview/confidence beside its lib
  // folder (lib/ or lib/<multiarch>/); a build tree's library keeps the source tree's path.
  std::vector<std::string> tried;
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&RendererScript), &info) && info.dli_fname) {
    std::error_code ec;
    const fs::path lib = fs::canonical(info.dli_fname, ec).parent_path();
    if (!ec) {
      for (const fs::path& prefix : {lib.parent_path(), lib.parent_path().parent_path()}) {
        const fs::path script = prefix / "share" / "twoview" / "confidence" / "render_dataset.py";
        if (fs::is_regular_file(script, ec)) return script.string();
        tried.push_back(script.string());
      }
    }
  }
  if (fs::is_regular_file(TWOVIEW_RENDERER_SCRIPT)) return TWOVIEW_RENDERER_SCRIPT;
  tried.push_back(TWOVIEW_RENDERER_SCRIPT);
  std::string list;
  for (const std::string& t : tried) list += (list.empty() ? "" : ", ") + t;
  throw InputError(what, "the renderer render_dataset.py is not installed (looked for " + list +
                             "); set TWOVIEW_RENDERER to its path");
}

std::string RendererPython() {
  const char* env = std::getenv("TWOVIEW_PYTHON");
  return env && *env ? env : "/usr/bin/python3";
}

std::string RunCapturingStdout(const std::vector<std::string>& argv, int* exit_code) {
  if (argv.empty()) throw std::invalid_argument("RunCapturingStdout: no program");
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  std::vector<std::string> storage = argv;
  std::vector<char*> args;
  for (std::string& a : storage) args.push_back(a.data());
  args.push_back(nullptr);
  // posix_spawn avoids a shell: no quoting problems with cache paths.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, storage[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (err != 0) {
    ::close(fds[0]);
    throw std::runtime_error("cannot start " + storage[0] + ": " + std::strerror(err));
  }
  std::string out;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n > 0) {
      out.append(buffer, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waitpid failed for " + storage[0]);
  }
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

}  // namespace twoview::datasets
