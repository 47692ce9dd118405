// A minimal solver of the fundamental matrix or the homography given by the caller (the Python
// module's `solver=` and `register_solver(..., model="F"|"H")`) in place of the seven- and
// four-point solvers of the robust loop: the sample's normalized points in (K^-1 applied),
// candidate matrices out (x1n^T F x0n = 0, or x1n ~ H x0n; any scale, none when it finds none).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace twoview {

// The minimal samples of the robust loop's own solvers of F (seven-point) and H (four-point).
constexpr int kFundamentalMinimalSample = 7;
constexpr int kHomographyMinimalSample = 4;

struct ModelSolverEntry {
  std::string name;
  int sample_size = 0;
  std::function<void(const std::vector<Eigen::Vector2d>& x0n,
                     const std::vector<Eigen::Vector2d>& x1n, std::vector<Eigen::Matrix3d>* models)>
      solve;

  // Calls solve on the indexed matches of x0n / x1n.
  void Solve(const std::vector<Eigen::Vector2d>& x0n, const std::vector<Eigen::Vector2d>& x1n,
             const std::vector<int>& sample, std::vector<Eigen::Matrix3d>* models) const {
    std::vector<Eigen::Vector2d> a, b;
    a.reserve(sample.size());
    b.reserve(sample.size());
    for (int i : sample) {
      a.push_back(x0n[i]);
      b.push_back(x1n[i]);
    }
    solve(a, b, models);
  }
};

}  // namespace twoview
