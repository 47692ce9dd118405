// Each `twoview` subcommand lives in its own cli/cmd_*.cc and registers itself:
//   TWOVIEW_REGISTER(Commands(), (CommandEntry{"pose", "what it does", SetupPose}))
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "geometry/util/registry.h"

namespace twoview::cli {

// Adds the subcommand's options to `app` and returns the function that runs it (exit code).
using CommandSetup = std::function<std::function<int()>(CLI::App& app)>;

struct CommandEntry {
  std::string name;
  std::string help;
  CommandSetup setup;
};

Registry<CommandEntry>& Commands();

}  // namespace twoview::cli
