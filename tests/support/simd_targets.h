// Runs a test body once for every SIMD target that the libraries' run-time dispatch can pick
// on this CPU, each time as the best one allowed (geometry/util/simd_target.h), so that the SSE4
// and AVX2 forms are tested on a machine whose best target is AVX-512 too.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "geometry/util/simd_target.h"

namespace twoview {

template <class Body>
void ForEachSimdTarget(const Body& body) {
  struct Restore {
    ~Restore() { UseSimdTarget("best"); }
  } restore;
  int tried = 0;
  for (const std::string& target : SimdTargets()) {
    UseSimdTarget(target);
    ASSERT_EQ(ActiveSimdTarget(), target);
    SCOPED_TRACE("SIMD target " + target);
    body();
    ++tried;
  }
  EXPECT_GE(tried, 1);
}

}  // namespace twoview
