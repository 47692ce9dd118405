// Five-point relative pose: Nister's method (PAMI 2004, with Stewenius' Gauss-Jordan form of
// the elimination) and a Sturm-sequence root finder for the degree-10 polynomial. Two
// additions make it robust where the degree-10 polynomial is ill-conditioned (short
// baselines, near pure rotation): every root is polished by Gauss-Newton on the ten original
// cubic constraints, and when the elimination has lost accuracy (a root's residual above
// 1e-9) the problem is solved again with another null-space vector dehomogenised (up to 8
// charts) and the solutions are merged.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace twoview {

// Essential matrices E with f1[i]^T E f0[i] = 0 for the five bearing vectors (E = [t]x R for
// cam1_from_cam0, X1 = R X0 + t). Appends the real solutions (at most 10, unit Frobenius norm,
// all entries finite, essential-constraint residual below 1e-6) to *Es and returns how many.
// The bearings need not be unit length. Degenerate input gives fewer (or no) solutions,
// never NaN.
int FivePointEssential(const Eigen::Vector3d f0[5], const Eigen::Vector3d f1[5],
                       std::vector<Eigen::Matrix3d>* Es);

}  // namespace twoview
