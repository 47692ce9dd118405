// Real roots of a univariate polynomial of low degree (the minimal solvers' degree-10 and
// cubic polynomials) by Sturm-sequence bisection and bracketed Newton refinement.
#pragma once

namespace twoview {

constexpr int kMaxSturmDegree = 10;

// Distinct real roots of p(x) = c[0] + c[1] x + ... + c[degree] x^degree, written to `roots`
// (room for `degree` values) in ascending order; returns how many. Zero leading coefficients
// lower the degree; a tiny nonzero one gives its large roots. Non-finite coefficients give no
// roots. Throws std::invalid_argument when `degree` is outside [0, kMaxSturmDegree].
// Near-multiple roots make a floating-point Sturm chain lose its signs. When the chain's
// remainders fall within 1e6 of their rounding error, the roots come instead from a slower
// isolation between the roots of p' (Rolle, recursively), which returns a near-double root
// once, and *well_conditioned (when given) is set to false; otherwise it is set to true.
int SturmRealRoots(const double* c, int degree, double* roots, bool* well_conditioned = nullptr);

}  // namespace twoview
