// Real roots of a univariate polynomial of low degree (the minimal solvers' degree-10 and
// cubic polynomials) by Sturm-sequence bisection and bracketed Newton refinement.
#pragma once

namespace twoview {

constexpr int kMaxSturmDegree = 10;

// Distinct real roots of p(x) = c[0] + c[1] x + ... + c[degree] x^degree, written to `roots`
// (room for `degree` values) in ascending order; returns how many. Leading coefficients that
// are negligible next to the largest one (|c_n| <= 1e-14 max |c_i|) are dropped: their roots
// lie near infinity. Non-finite coefficients give no roots. Throws std::invalid_argument when
// `degree` is outside [0, kMaxSturmDegree].
int SturmRealRoots(const double* c, int degree, double* roots);

}  // namespace twoview
