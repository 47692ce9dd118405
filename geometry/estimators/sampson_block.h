// The robust loop's scoring kernel over a block of matches in structure-of-arrays form, in the
// widest double vectors of the CPU (Highway, dispatched at run time: SSE2 to AVX-512; the build
// itself targets the baseline ISA, never -march=native). The values are those of
// SampsonTermsOf (sampson_error.h) bit for bit: the same products and sums in the same order,
// compiled without contraction into fused multiply-adds (tests/geometry/test_sampson_agreement.cc
// compares them).
#pragma once

#include <cstddef>

#include "geometry/estimators/sampson_error.h"

namespace twoview {

// For k < count, with the terms of match (u0[k], v0[k]) <-> (u1[k], v1[k]) under M:
//   capped[k] = r^2 / den where r^2 < cap_sq den, else cap_sq (a zero or NaN den gives the cap);
//   errors[k] = r^2 / den where den > 0, else +infinity (SampsonErrorSqPx), if errors is not null.
void SampsonBlock(const Eigen::Matrix3d& M, const SampsonWeights& w, const double* u0,
                  const double* v0, const double* u1, const double* v1, size_t count, double cap_sq,
                  double* capped, double* errors);

// den[k], Sampson's denominator of match k (SampsonTermsOf's), and inv_den[k] = 1 / den[k], for
// k < count: the weights of the reweighted eight-point refit.
void SampsonDenominators(const Eigen::Matrix3d& M, const SampsonWeights& w, const double* u0,
                         const double* v0, const double* u1, const double* v1, size_t count,
                         double* den, double* inv_den);

// Name of the instruction set the dispatcher picked (e.g. "AVX3", "AVX2", "SSE2").
const char* SampsonBlockTarget();

}  // namespace twoview
