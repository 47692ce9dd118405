// The command line's side of error messages. The library names what a user gave by its option
// key ("image0 a.png: ...", "threshold_px: must be positive", "give image 1 its own camera
// (`camera1`)"), the words a Python or study user typed; the command line shows its flags
// instead (--image0, --threshold-px, --camera1). Typos in commands and flags get the nearest
// name (geometry/util/nearest_name.h).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace twoview::cli {

// The flag of `command` that option `key` is given with ("--threshold-px" for threshold_px,
// "--camera" for camera0), or "" when the command has none.
std::string FlagOfKey(const CLI::App& command, const std::string& key);

// `message` with its leading key and every `key` in backquotes written as `command`'s flags;
// a backquoted key without a flag loses its backquotes.
std::string KeysToFlags(const std::string& message, const CLI::App& command);

// "unknown command 'foo' (did you mean 'flow'?; commands: ...)" for a first argument that is
// no command, or "" when `word` is one.
std::string UnknownCommandMessage(const CLI::App& app, const std::string& word);

// One line for CLI11's "arguments were not expected": each unknown flag with the nearest
// flag of `command`, each unexpected value named.
std::string UnexpectedArgumentsMessage(const CLI::App& command,
                                       const std::vector<std::string>& extras);

}  // namespace twoview::cli
