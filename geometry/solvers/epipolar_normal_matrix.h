// The normal matrix A^T W A of the linear epipolar system a_i . vec(M) = 0 (x1^T M x0 = 0, vec
// row-major, a_i = kron(q_i, p_i) with p = (u0, v0, 1), q = (u1, v1, 1)) that the eight-point
// fits of E and F solve. Its 81 entries are the 36 weighted moments sum w q_a q_b p_c p_d, so
// each point costs one 6 x 6 product of its monomials in place of a 9 x 9 rank-one update
// (the refits of 30 F fits on 1500-2200 matches: 39 M instructions against 57 M for Eigen's rank
// update of the 9 x n matrix A^T, callgrind).
#pragma once

#include <cstddef>

#include <Eigen/Core>

namespace twoview {

class EpipolarNormalMatrix {
 public:
  void Add(double u0, double v0, double u1, double v1, double w) {
    const double p[6] = {u0 * u0, u0 * v0, u0, v0 * v0, v0, 1.0};
    const double q[6] = {w * u1 * u1, w * u1 * v1, w * u1, w * v1 * v1, w * v1, w};
    for (int a = 0; a < 6; ++a)
      for (int c = 0; c < 6; ++c) moments_[a][c] += q[a] * p[c];
  }
  // Add for points k < n of structure-of-arrays coordinates, weights w[k] (1 where w is null),
  // in vector registers (Highway, dispatched at run time): the same products and sums in the
  // same order, so the same moments bit for bit.
  void AddAll(const double* u0, const double* v0, const double* u1, const double* v1,
              const double* w, size_t n);

  // The 9 x 9 matrix sum w a a^T (symmetric, both triangles filled).
  Eigen::Matrix<double, 9, 9> Matrix() const {
    // Index of the product x_i x_j (i <= j < 3) in the monomial lists above.
    static constexpr int kPair[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    Eigen::Matrix<double, 9, 9> N;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c)
        for (int b = 0; b < 3; ++b)
          for (int d = 0; d < 3; ++d) N(3 * a + c, 3 * b + d) = moments_[kPair[a][b]][kPair[c][d]];
    return N;
  }

 private:
  // moments_[a][c] = sum w q_a p_c; columns 6 and 7 pad each row to 8 doubles for the vectors.
  alignas(64) double moments_[6][8] = {};
};

}  // namespace twoview
