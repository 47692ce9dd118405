// `twoview`: one program, one subcommand per job (pose, synth, solve, flow, depth, ...).
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>

#include "experiments/cli/command.h"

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help/--version exit 0; usage errors exit 2 with one line.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "twoview: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    return run ? run() : 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "twoview: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "twoview: internal error: " << e.what() << "\n";
    return 1;
  }
}
