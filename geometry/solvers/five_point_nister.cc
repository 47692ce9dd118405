#include "geometry/solvers/five_point_nister.h"

#include "geometry/solvers/essential_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include "geometry/solvers/sturm.h"

namespace twoview {
namespace {

constexpr int kPolishIterations = 10;
constexpr double kPolishedResidual = 1e-14;  // no polishing below (rounding level)
// Essential-constraint residual (unit-norm E) above which a chart is retried with another
// basis vector dehomogenised, and above which a polished candidate is not a solution.
constexpr double kRetryResidual = 1e-9;
constexpr double kMaxResidual = 1e-6;
constexpr double kDuplicate = 1e-6;  // Frobenius distance of unit-norm solutions

// Monomials in (x, y, z) as exponent triples. Degree 1 is [x, y, z, 1]; degree 3 follows
// Nister's order, so the first ten columns are the ones Gauss-Jordan eliminates and rows 4..9
// of the reduced system lead with x^2 z, x^2, y^2 z, y^2, xyz, xy.
struct Exponent {
  int x, y, z;
};
constexpr Exponent kMono1[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};
constexpr Exponent kMono2[10] = {{2, 0, 0}, {1, 1, 0}, {1, 0, 1}, {1, 0, 0}, {0, 2, 0},
                                 {0, 1, 1}, {0, 1, 0}, {0, 0, 2}, {0, 0, 1}, {0, 0, 0}};
constexpr Exponent kMono3[20] = {{3, 0, 0}, {0, 3, 0}, {2, 1, 0}, {1, 2, 0}, {2, 0, 1},
                                 {2, 0, 0}, {0, 2, 1}, {0, 2, 0}, {1, 1, 1}, {1, 1, 0},
                                 {1, 0, 2}, {1, 0, 1}, {1, 0, 0}, {0, 1, 2}, {0, 1, 1},
                                 {0, 1, 0}, {0, 0, 3}, {0, 0, 2}, {0, 0, 1}, {0, 0, 0}};

template <int N>
constexpr int IndexOf(const Exponent (&table)[N], const Exponent& a, const Exponent& b) {
  for (int i = 0; i < N; ++i) {
    if (table[i].x == a.x + b.x && table[i].y == a.y + b.y && table[i].z == a.z + b.z) return i;
  }
  return -1;
}

// Where the product of two monomials lands: degree 1 x 1 -> 2 and degree 2 x 1 -> 3.
struct ProductTables {
  int m11[4][4];
  int m21[10][4];
};
constexpr ProductTables MakeProductTables() {
  ProductTables t{};
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) t.m11[i][j] = IndexOf(kMono2, kMono1[i], kMono1[j]);
    for (int i = 0; i < 10; ++i) t.m21[i][j] = IndexOf(kMono3, kMono2[i], kMono1[j]);
  }
  return t;
}
constexpr ProductTables kProducts = MakeProductTables();

// c += s a b for linear a, b (kMono1) into a quadratic c (kMono2).
inline void MulAdd11(const double* a, const double* b, double s, double* c) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) c[kProducts.m11[i][j]] += s * a[i] * b[j];
  }
}

// c += a b for quadratic a and linear b into a cubic c (kMono3).
inline void MulAdd21(const double* a, const double* b, double* c) {
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 4; ++j) c[kProducts.m21[i][j]] += a[i] * b[j];
  }
}

using Constraints = Eigen::Matrix<double, 10, 20, Eigen::RowMajor>;

// The ten cubic constraints on E = x X + y Y + z Z + W, where P[r][c] holds entry (r, c) of
// X, Y, Z, W: the nine entries of E E^T E - tr(E E^T) E / 2 (Nister's eqs. 20-22) and det E.
void CubicConstraints(const double P[3][3][4], Constraints* M) {
  double EEt[3][3][10] = {};
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) MulAdd11(P[i][k], P[j][k], 1.0, EEt[i][j]);
    }
  }
  for (int m = 0; m < 10; ++m) {
    EEt[1][0][m] = EEt[0][1][m];
    EEt[2][0][m] = EEt[0][2][m];
    EEt[2][1][m] = EEt[1][2][m];
    const double half_trace = 0.5 * (EEt[0][0][m] + EEt[1][1][m] + EEt[2][2][m]);
    for (int i = 0; i < 3; ++i) EEt[i][i][m] -= half_trace;
  }
  M->setZero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) MulAdd21(EEt[i][k], P[k][j], M->row(3 * i + j).data());
    }
  }
  // det E = row0 . (row1 x row2).
  for (int j = 0; j < 3; ++j) {
    const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
    double cofactor[10] = {};
    MulAdd11(P[1][j1], P[2][j2], 1.0, cofactor);
    MulAdd11(P[1][j2], P[2][j1], -1.0, cofactor);
    MulAdd21(cofactor, P[0][j], M->row(9).data());
  }
}

// c += s a b for polynomials in z (ascending coefficients).
inline void PolyMulAdd(const double* a, int da, const double* b, int db, double s, double* c) {
  for (int i = 0; i <= da; ++i) {
    for (int j = 0; j <= db; ++j) c[i + j] += s * a[i] * b[j];
  }
}

inline double PolyEval(const double* c, int d, double z) {
  double v = c[d];
  for (int i = d - 1; i >= 0; --i) v = v * z + c[i];
  return v;
}

// B(z) [x, y, 1]^T = 0 from Nister's eliminations <e> - z<f>, <g> - z<h>, <i> - z<j> on the
// reduced rows 4..9 (columns 10..19 of G hold the coefficients of the monomials left after
// Gauss-Jordan: xz^2, xz, x, yz^2, yz, y, z^3, z^2, z, 1). B's columns have degree 3, 3, 4.
struct PolyMatrix {
  double b[3][3][5] = {};
  static constexpr int kDegree[3] = {3, 3, 4};
};

PolyMatrix EliminateToB(const Constraints& G) {
  PolyMatrix B;
  for (int r = 0; r < 3; ++r) {
    const double* e = G.row(4 + 2 * r).data() + 10;
    const double* f = G.row(5 + 2 * r).data() + 10;
    double* bx = B.b[r][0];
    double* by = B.b[r][1];
    double* b1 = B.b[r][2];
    bx[0] = e[2], bx[1] = e[1] - f[2], bx[2] = e[0] - f[1], bx[3] = -f[0];
    by[0] = e[5], by[1] = e[4] - f[5], by[2] = e[3] - f[4], by[3] = -f[3];
    b1[0] = e[9], b1[1] = e[8] - f[9], b1[2] = e[7] - f[8], b1[3] = e[6] - f[7], b1[4] = -f[6];
  }
  return B;
}

// det B(z), degree 10, by cofactor expansion along the first row.
void DeterminantPolynomial(const PolyMatrix& B, double det[11]) {
  const auto& b = B.b;
  double m0[8] = {}, m1[8] = {}, m2[7] = {};
  PolyMulAdd(b[1][1], 3, b[2][2], 4, 1.0, m0);
  PolyMulAdd(b[1][2], 4, b[2][1], 3, -1.0, m0);
  PolyMulAdd(b[1][0], 3, b[2][2], 4, 1.0, m1);
  PolyMulAdd(b[1][2], 4, b[2][0], 3, -1.0, m1);
  PolyMulAdd(b[1][0], 3, b[2][1], 3, 1.0, m2);
  PolyMulAdd(b[1][1], 3, b[2][0], 3, -1.0, m2);
  std::fill(det, det + 11, 0.0);
  PolyMulAdd(b[0][0], 3, m0, 7, 1.0, det);
  PolyMulAdd(b[0][1], 3, m1, 7, -1.0, det);
  PolyMulAdd(b[0][2], 4, m2, 6, 1.0, det);
}

// (x, y) for a root z: the null vector of B(z), taken as the largest cross product of two of
// its rows (the best-conditioned pair). False when it is at infinity.
bool SolveXY(const PolyMatrix& B, double z, double* x, double* y) {
  Eigen::Matrix3d Bz;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Bz(r, c) = PolyEval(B.b[r][c], PolyMatrix::kDegree[c], z);
  }
  const Eigen::Vector3d r0 = Bz.row(0), r1 = Bz.row(1), r2 = Bz.row(2);
  const Eigen::Vector3d c01 = r0.cross(r1), c02 = r0.cross(r2), c12 = r1.cross(r2);
  const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
  const Eigen::Vector3d& v = n01 >= n02 ? (n01 >= n12 ? c01 : c12) : (n02 >= n12 ? c02 : c12);
  if (v(2) == 0) return false;
  *x = v(0) / v(2);
  *y = v(1) / v(2);
  return std::isfinite(*x) && std::isfinite(*y);
}

// In-place Gauss-Jordan with partial pivoting on the first ten columns (the monomials that
// Nister's elimination removes); false when they are singular.
bool GaussJordan(Constraints* M) {
  for (int c = 0; c < 10; ++c) {
    int pivot = c;
    for (int r = c + 1; r < 10; ++r) {
      if (std::abs((*M)(r, c)) > std::abs((*M)(pivot, c))) pivot = r;
    }
    if (!(std::abs((*M)(pivot, c)) > 0)) return false;
    if (pivot != c) M->row(pivot).swap(M->row(c));
    double* prow = M->row(c).data();
    const double inv = 1.0 / prow[c];
    for (int j = 0; j < 20; ++j) prow[j] *= inv;
    for (int r = 0; r < 10; ++r) {
      if (r == c) continue;
      double* row = M->row(r).data();
      const double f = row[c];
      for (int j = 0; j < 20; ++j) row[j] -= f * prow[j];
    }
  }
  return M->allFinite();
}

// The twenty cubic monomials (kMono3 order) at (x, y, z) and their partial derivatives.
void Monomials(const Eigen::Vector3d& v, double m[20], double dm[3][20]) {
  const double px[4] = {1, v(0), v(0) * v(0), v(0) * v(0) * v(0)};
  const double py[4] = {1, v(1), v(1) * v(1), v(1) * v(1) * v(1)};
  const double pz[4] = {1, v(2), v(2) * v(2), v(2) * v(2) * v(2)};
  for (int i = 0; i < 20; ++i) {
    const Exponent& e = kMono3[i];
    m[i] = px[e.x] * py[e.y] * pz[e.z];
    dm[0][i] = e.x ? e.x * px[e.x - 1] * py[e.y] * pz[e.z] : 0;
    dm[1][i] = e.y ? e.y * px[e.x] * py[e.y - 1] * pz[e.z] : 0;
    dm[2][i] = e.z ? e.z * px[e.x] * py[e.y] * pz[e.z - 1] : 0;
  }
}

// One Gauss-Newton step on the ten original cubic constraints M m(x, y, z) = 0: recovers the
// digits the elimination loses on ill-conditioned problems (short baselines, near-planar
// scenes). False when the step is not finite.
bool GaussNewtonStep(const Constraints& M, Eigen::Vector3d* xyz) {
  double m[20], dm[3][20];
  Monomials(*xyz, m, dm);
  Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
  for (int i = 0; i < 10; ++i) {
    const double* row = M.row(i).data();
    double r = 0, j0 = 0, j1 = 0, j2 = 0;
    for (int k = 0; k < 20; ++k) {
      r += row[k] * m[k];
      j0 += row[k] * dm[0][k];
      j1 += row[k] * dm[1][k];
      j2 += row[k] * dm[2][k];
    }
    const Eigen::Vector3d j(j0, j1, j2);
    JtJ.noalias() += j * j.transpose();
    Jtr += r * j;
  }
  const Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
  if (!step.allFinite()) return false;
  *xyz += step;
  return true;
}

// ||E E^T E - tr(E E^T) E / 2||_F + |det E| for a unit-norm E: zero for an essential matrix.
double EssentialResidual(const Eigen::Matrix3d& E) {
  const Eigen::Matrix3d EEt = E * E.transpose();
  return (EEt * E - 0.5 * EEt.trace() * E).norm() + std::abs(E.determinant());
}

struct Candidate {
  Eigen::Matrix3d E;
  double residual;
};

// Unit-norm E for the coefficients (x, y, z, 1) of the basis; false when not finite.
bool ToEssential(const Eigen::Matrix<double, 9, 4>& basis, const Eigen::Vector3d& xyz,
                 Eigen::Matrix3d* E) {
  const Eigen::Matrix<double, 9, 1> e = basis * Eigen::Vector4d(xyz(0), xyz(1), xyz(2), 1.0);
  const double norm = e.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return false;
  *E << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  *E /= norm;
  return true;
}

// Nister's method in one chart, E = x X + y Y + z Z + W with the basis' columns X, Y, Z, W.
// Appends the polished candidates; returns the largest residual before polishing (how much
// accuracy the elimination lost), or infinity when the elimination or a back-substitution
// failed or there was no real root.
double SolveInChart(const Eigen::Matrix<double, 9, 4>& basis, std::vector<Candidate>* out) {
  double P[3][3][4];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 4; ++k) P[r][c][k] = basis(3 * r + c, k);
    }
  }
  Constraints M;
  CubicConstraints(P, &M);
  Constraints G = M;
  if (!GaussJordan(&G)) return std::numeric_limits<double>::infinity();
  const PolyMatrix B = EliminateToB(G);
  double det[11];
  DeterminantPolynomial(B, det);
  double roots[10];
  bool well_conditioned = true;
  const int num_roots = SturmRealRoots(det, 10, roots, &well_conditioned);
  // Near-double roots (ill-conditioned in this chart's hidden variable) are a reason to retry.
  double worst = well_conditioned ? 0.0 : std::numeric_limits<double>::infinity();
  for (int k = 0; k < num_roots; ++k) {
    Eigen::Vector3d xyz(0, 0, roots[k]);
    Eigen::Matrix3d E;
    if (!SolveXY(B, roots[k], &xyz(0), &xyz(1)) || !ToEssential(basis, xyz, &E)) {
      worst = std::numeric_limits<double>::infinity();
      continue;
    }
    double residual = EssentialResidual(E);
    worst = std::max(worst, residual);
    // Polish until the residual is at rounding level, keeping the best iterate (on
    // ill-conditioned problems Gauss-Newton may first climb before it converges).
    Eigen::Matrix3d best_E = E;
    double best_residual = residual;
    for (int it = 0; it < kPolishIterations && best_residual > kPolishedResidual; ++it) {
      if (!GaussNewtonStep(M, &xyz) || !ToEssential(basis, xyz, &E)) break;
      residual = EssentialResidual(E);
      if (residual < best_residual) best_E = E, best_residual = residual;
    }
    if (best_residual <= kMaxResidual) out->push_back({best_E, best_residual});
  }
  // No real root at all is suspect too: a real scene has at least one real solution.
  return num_roots > 0 ? worst : std::numeric_limits<double>::infinity();
}

}  // namespace

int FivePointEssential(const Eigen::Vector3d f0[5], const Eigen::Vector3d f1[5],
                       std::vector<Eigen::Matrix3d>* Es) {
  // Epipolar constraints f1^T E f0 = 0, one column per point, E row-major.
  Eigen::Matrix<double, 9, 5> A;
  for (int i = 0; i < 5; ++i) {
    for (int r = 0; r < 3; ++r) A.block<3, 1>(3 * r, i) = f1[i](r) * f0[i];
  }
  if (!A.allFinite()) return 0;
  // The last four columns of Q are orthogonal to the constraints' span, so every solution
  // satisfies the five constraints even when the points are degenerate.
  const Eigen::HouseholderQR<Eigen::Matrix<double, 9, 5>> qr(A);
  Eigen::Matrix<double, 9, 4> null_basis = Eigen::Matrix<double, 9, 4>::Zero();
  null_basis.bottomRows<4>().setIdentity();
  null_basis.applyOnTheLeft(qr.householderQ());  // Q's last four columns

  // When the elimination lost accuracy, roots may be lost with it: solve again with another
  // basis vector dehomogenised (and so another hidden variable) and merge the solutions.
  // Charts 0-3 rotate the QR basis' columns, charts 4-7 those of an orthogonal mix of them.
  // One chart suffices for 97 % of general (noise-free or 0.5 px) samples, 94 % of forward
  // and 85 % of near-planar ones; short baselines retry more (minimal_problems.h's types).
  Eigen::Matrix4d mix;
  mix << 1, 1, 1, 1, 1, -1, 1, -1, 1, 1, -1, -1, 1, -1, -1, 1;
  const Eigen::Matrix<double, 9, 4> mixed_basis = null_basis * (0.5 * mix);
  std::vector<Candidate> candidates;
  for (int chart = 0; chart < 8; ++chart) {
    const Eigen::Matrix<double, 9, 4>& source = chart < 4 ? null_basis : mixed_basis;
    Eigen::Matrix<double, 9, 4> basis;
    for (int k = 0; k < 4; ++k) basis.col(k) = source.col((k + chart) % 4);
    if (SolveInChart(basis, &candidates) <= kRetryResidual) break;
  }

  // Merge duplicates (E and -E are the same solution), keep the ten most accurate.
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.residual < b.residual; });
  int count = 0;
  const size_t first = Es->size();
  for (const Candidate& c : candidates) {
    bool duplicate = false;
    for (size_t i = first; i < Es->size() && !duplicate; ++i) {
      duplicate = std::min(((*Es)[i] - c.E).norm(), ((*Es)[i] + c.E).norm()) < kDuplicate;
    }
    if (duplicate) continue;
    Es->push_back(c.E);
    if (++count == 10) break;
  }
  return count;
}

namespace {

int FivePointNisterSturm(const opengv::bearingVectors_t& f0, const opengv::bearingVectors_t& f1,
                         const std::vector<int>& idx, std::vector<Eigen::Matrix3d>* Es) {
  const Eigen::Vector3d a[5] = {f0[idx[0]], f0[idx[1]], f0[idx[2]], f0[idx[3]], f0[idx[4]]};
  const Eigen::Vector3d b[5] = {f1[idx[0]], f1[idx[1]], f1[idx[2]], f1[idx[3]], f1[idx[4]]};
  return FivePointEssential(a, b, Es);
}

}  // namespace

TWOVIEW_REGISTER(EssentialSolvers(),
                 (EssentialSolverEntry{
                     "nister-sturm",
                     "five-point, Nister's method with a Sturm-sequence root finder (ours)", 5,
                     FivePointNisterSturm}))

}  // namespace twoview
