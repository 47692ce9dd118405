// Runs a test body once for every SIMD target that the libraries' run-time dispatch can pick
// on this CPU (Highway's targets compiled in and supported), each time as the only target, so
// that the SSE4 and AVX2 forms are tested on a machine whose best target is AVX-512 too.
#pragma once

#include <cstdint>
#include <string>

#include <gtest/gtest.h>
#include <hwy/targets.h>

namespace twoview {

template <class Body>
void ForEachSimdTarget(const Body& body) {
  struct Restore {
    ~Restore() { hwy::SetSupportedTargetsForTest(0); }  // the normal choice again
  } restore;
  int tried = 0;
  for (const int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);  // also resets the dispatch tables' choice
    SCOPED_TRACE(std::string("SIMD target ") + hwy::TargetName(target));
    body();
    ++tried;
  }
  EXPECT_GE(tried, 1);
}

}  // namespace twoview
