// `twoview`: one program, one subcommand per job (pose, synth, solve, flow, depth, ...).
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <stdexcept>

#include "experiments/cli/cli_messages.h"
#include "experiments/cli/command.h"
#include "geometry/util/simd_target.h"
#include "geometry/util/utf8.h"

namespace twoview::cli {
Registry<CommandEntry>& Commands() {
  static Registry<CommandEntry> registry("command");
  return registry;
}
}  // namespace twoview::cli

namespace {
// An installed program reads its data (docs/paper/*.csv for `report --reported`) from
// PREFIX/share/twoview beside its bin/; a build tree's program keeps the compiled-in source
// path. An explicit TWOVIEW_PAPER_DIR wins.
void FindInstalledData() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || std::getenv("TWOVIEW_PAPER_DIR")) return;
  const auto paper = exe.parent_path().parent_path() / "share" / "twoview" / "paper";
  if (std::filesystem::is_directory(paper, ec)) ::setenv("TWOVIEW_PAPER_DIR", paper.c_str(), 0);
}
}  // namespace

int main(int argc, char** argv) {
  FindInstalledData();
  CLI::App app{"twoview: two-view structure from motion (pose, depth, studies)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "twoview 0.1.0");
  std::function<int()> run;
  for (const auto& info : twoview::cli::Commands().entries()) {
    CLI::App* sub = app.add_subcommand(info.name, info.help);
    auto runner = info.setup(*sub);
    sub->callback([&run, runner] { run = runner; });
  }
  // Arguments end up in JSON outputs, which must be UTF-8: reject others up front.
  for (int i = 1; i < argc; ++i) {
    if (!twoview::IsValidUtf8(argv[i])) {
      std::cerr << "twoview: error: argument " << i << " is not valid UTF-8\n";
      return 2;
    }
  }
  try {  // a lower instruction set for the SIMD kernels, to measure what another CPU runs
    twoview::UseSimdTargetFromEnvironment();
  } catch (const std::invalid_argument& e) {
    std::cerr << "twoview: error: TWOVIEW_SIMD_TARGET: " << e.what() << "\n";
    return 2;
  }
  // The command: the first argument that is not an option (only --help and --version come
  // before it).
  CLI::App* command = nullptr;
  for (int i = 1; i < argc && !command; ++i) {
    if (argv[i][0] == '-') continue;
    const std::string unknown = twoview::cli::UnknownCommandMessage(app, argv[i]);
    if (!unknown.empty()) {
      std::cerr << "twoview: " << unknown << "\n";
      return 2;
    }
    command = app.get_subcommand(argv[i]);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {
    std::cerr << "twoview: "
              << (command ? twoview::cli::UnexpectedArgumentsMessage(*command, command->remaining())
                          : std::string(e.what()))
              << " (see --help)\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    // --help/--version exit 0; usage errors exit 2 with one line.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "twoview: " << e.what() << " (see --help)\n";
    return 2;
  }
  // The error contract, in one place: bad input (InputError, geometry/util/input_error.h, and
  // every other std::invalid_argument of input validation) is one line and exit 2; anything
  // else escaping a command is a bug and exits 1. The library names option keys; the message
  // shows the command's flags (cli_messages.h).
  try {
    return run ? run() : 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "twoview: error: "
              << (command ? twoview::cli::KeysToFlags(e.what(), *command) : std::string(e.what()))
              << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "twoview: internal error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "twoview: internal error: " << e.what() << "\n";
    return 1;
  }
}
