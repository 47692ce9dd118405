// `--verbose`: one line per stage on stderr, with the seconds since the command started, so
// that a long run (a full-resolution pair takes seconds) shows where it is.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "geometry/util/timer.h"

namespace twoview::cli {

class Progress {
 public:
  void AddFlag(CLI::App& app) {
    app.add_flag("--verbose,-v", on_, "print stage-by-stage progress to stderr");
  }
  void operator()(const std::string& message) const {
    if (on_) std::fprintf(stderr, "[%7.2f s] %s\n", watch_.ElapsedMs() / 1000.0, message.c_str());
  }
  // For library functions that take a progress callback; empty when off.
  std::function<void(const std::string&)> Callback() const {
    if (!on_) return {};
    return [this](const std::string& m) { (*this)(m); };
  }

 private:
  bool on_ = false;
  Stopwatch watch_;
};

}  // namespace twoview::cli
