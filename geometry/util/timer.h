// Wall-clock stopwatch in milliseconds, the one timer of the code base (stage timings in
// result files; benchmarks use Google Benchmark).
#pragma once

#include <chrono>

namespace twoview {

class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  void Restart() { start_ = Clock::now(); }
  double ElapsedMs() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

}  // namespace twoview
