#include "geometry/solvers/sturm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace twoview {
namespace {

constexpr int kN = kMaxSturmDegree;
constexpr double kEps = 2.220446049250313e-16;
constexpr double kReliableMargin = 1e6;

inline double Horner(const double* c, int d, double x) {
  double v = c[d];
  for (int i = d - 1; i >= 0; --i) v = v * x + c[i];
  return v;
}

inline void HornerWithDerivative(const double* c, int d, double x, double* f, double* df) {
  double v = c[d], dv = 0;
  for (int i = d - 1; i >= 0; --i) {
    dv = dv * x + v;
    v = v * x + c[i];
  }
  *f = v;
  *df = dv;
}

double MaxAbs(const double* c, int d) {
  double m = 0;
  for (int i = 0; i <= d; ++i) m = std::max(m, std::abs(c[i]));
  return m;
}

// Sturm chain p_0 = p, p_1 = p' / n, p_{k+1} = s_k (q_k p_k - p_{k-1}), i.e. minus the
// remainder of p_{k-1} / p_k scaled by s_k > 0 (which keeps the sign pattern). Only the last
// two polynomials and the quotients q_k are stored: the chain is evaluated backwards,
// p_{k-1} = q_k p_k - p_{k+1} / s_k, the stable direction of this three-term recurrence (the
// forward direction loses the small late members to cancellation). The quotients are linear
// unless a degree drops by two.
struct SturmChain {
  double q[kN][kN + 1];
  int qd[kN];
  double inv_s[kN];
  double last[kN + 1], second_last[kN + 1];
  int d_last = 0, d_second_last = 0;
  int len = 0;  // polynomials in the chain
  int changes_neg_inf = 0, changes_pos_inf = 0;
  // Smallest ratio of a remainder's leading coefficient to its rounding error: below
  // kReliableMargin the chain's signs (and so its root counts) are not to be trusted.
  double margin = std::numeric_limits<double>::infinity();

  void Build(const double* monic, int degree);
  int SignChanges(double x) const;
};

// Divides a (degree da) by b (degree db): quotient into q (degree da - db); a keeps the
// remainder in its db lowest coefficients.
void Divide(double* a, int da, const double* b, int db, double* q) {
  const double inv = 1.0 / b[db];
  for (int i = da - db; i >= 0; --i) {
    const double f = a[i + db] * inv;
    q[i] = f;
    for (int j = 0; j <= db; ++j) a[i + j] -= f * b[j];
  }
}

// Sign changes of a sequence, zeros skipped.
struct SignCounter {
  int changes = 0;
  double last = 0;
  void Visit(double v) {
    if (v == 0) return;
    if (last != 0 && ((v < 0) != (last < 0))) ++changes;
    last = v;
  }
};

void SturmChain::Build(const double* monic, int degree) {
  double prev[kN + 1], cur[kN + 1], rem[kN + 1];
  std::copy(monic, monic + degree + 1, prev);
  for (int i = 1; i <= degree; ++i) cur[i - 1] = monic[i] * i / degree;
  int dprev = degree, dcur = degree - 1;
  SignCounter neg, pos;  // signs at -inf and +inf: those of the leading coefficients
  auto visit_infinities = [&](const double* p, int d) {
    pos.Visit(p[d]);
    neg.Visit(d % 2 ? -p[d] : p[d]);
  };
  visit_infinities(prev, dprev);
  visit_infinities(cur, dcur);
  len = 2;
  for (int k = 1; dcur > 0; ++k) {
    std::copy(prev, prev + dprev + 1, rem);
    Divide(rem, dprev, cur, dcur, q[k]);
    qd[k] = dprev - dcur;
    // Coefficients at rounding level of the division are zero: drops the degree, or ends
    // the chain at the gcd (multiple roots).
    const double tol = 16 * kEps * (MaxAbs(prev, dprev) + MaxAbs(q[k], qd[k]) * MaxAbs(cur, dcur));
    int drem = dcur - 1;
    margin = std::min(margin, tol > 0 ? std::abs(rem[drem]) / tol : margin);
    while (drem >= 0 && std::abs(rem[drem]) <= tol) --drem;
    if (drem < 0) break;
    inv_s[k] = MaxAbs(rem, drem);
    std::copy(cur, cur + dcur + 1, prev);
    dprev = dcur;
    for (int i = 0; i <= drem; ++i) cur[i] = -rem[i] / inv_s[k];
    dcur = drem;
    visit_infinities(cur, dcur);
    ++len;
  }
  std::copy(cur, cur + dcur + 1, last);
  std::copy(prev, prev + dprev + 1, second_last);
  d_last = dcur;
  d_second_last = dprev;
  changes_neg_inf = neg.changes;
  changes_pos_inf = pos.changes;
}

int SturmChain::SignChanges(double x) const {
  double b = Horner(last, d_last, x);                // p_{k+1}
  double a = Horner(second_last, d_second_last, x);  // p_k
  SignCounter counter;
  counter.Visit(b);
  counter.Visit(a);
  for (int k = len - 2; k >= 1; --k) {
    const double next = Horner(q[k], qd[k], x) * a - b * inv_s[k];  // p_{k-1}
    counter.Visit(next);
    b = a;
    a = next;
  }
  return counter.changes;
}

// Fujiwara's bound on the roots' magnitude of a monic polynomial, widened slightly so the
// bracket's ends are not roots.
double RootBound(const double* monic, int n) {
  double b = 0;
  for (int k = 1; k <= n; ++k) {
    double a = std::abs(monic[n - k]);
    if (k == n) a *= 0.5;
    if (a > 0) b = std::max(b, k == 1 ? a : std::pow(a, 1.0 / k));
  }
  return b > 0 ? 2.02 * b : 1.0;
}

// One root in (a, b]: safeguarded Newton (Newton inside the bracket when it shrinks the
// bracket fast enough, bisection otherwise).
double RefineRoot(const double* p, int d, double a, double b) {
  double fa = Horner(p, d, a), fb = Horner(p, d, b);
  if (fb == 0) return b;
  if (fa == 0) return a;
  if ((fa < 0) == (fb < 0)) {
    // No sign change (a double root or a near-touching pair): Newton from the midpoint,
    // kept inside the interval.
    // Newton converges only linearly to a double root: allow enough steps.
    double x = 0.5 * (a + b);
    for (int it = 0; it < 100; ++it) {
      double f, df;
      HornerWithDerivative(p, d, x, &f, &df);
      const double xn = x - f / df;
      if (!(xn >= a && xn <= b)) break;
      const bool converged = std::abs(xn - x) <= 4 * kEps * std::abs(x);
      x = xn;
      if (converged) break;
    }
    return x;
  }
  if (fa > 0) std::swap(a, b);  // now p(a) < 0 < p(b)
  double x = 0.5 * (a + b), dx = std::abs(b - a), dx_old = dx;
  double f, df;
  HornerWithDerivative(p, d, x, &f, &df);
  if (f == 0) return x;
  (f < 0 ? a : b) = x;
  for (int it = 0; it < 100; ++it) {
    const bool newton_outside = ((x - b) * df - f) * ((x - a) * df - f) > 0;
    const bool newton_slow = std::abs(2 * f) > std::abs(dx_old * df);
    dx_old = dx;
    if (newton_outside || newton_slow) {
      dx = 0.5 * (b - a);
      const double xn = a + dx;
      if (xn == a || xn == b) break;  // the bracket is down to adjacent doubles
      x = xn;
    } else {
      dx = f / df;
      const double xn = x - dx;
      if (xn == x) break;
      x = xn;
      // Newton converges quadratically: after a step this small, the error is ~dx^2.
      if (std::abs(dx) <= 1e-9 * std::abs(x)) break;
    }
    if (std::abs(dx) <= 2 * kEps * std::abs(x)) break;
    HornerWithDerivative(p, d, x, &f, &df);
    if (f == 0) break;
    (f < 0 ? a : b) = x;
  }
  return x;
}

struct Isolator {
  const SturmChain& chain;
  const double* p;  // the monic polynomial
  int degree;
  double* roots;
  int capacity;
  int count = 0;

  void Run(double a, double b, int sa, int sb, int depth) {
    const int k = sa - sb;
    if (k <= 0 || count >= capacity) return;
    if (k == 1) {
      roots[count++] = RefineRoot(p, degree, a, b);
      return;
    }
    const double m = 0.5 * (a + b);
    if (depth >= 80 || m <= a || m >= b) {  // a cluster below the resolution: one root
      roots[count++] = m;
      return;
    }
    const int sm = chain.SignChanges(m);
    Run(a, m, sa, sm, depth + 1);
    Run(m, b, sm, sb, depth + 1);
  }
};

// Fallback isolation when the Sturm chain is unreliable: p is monotone between consecutive
// roots of p' (Rolle), which are found the same way, recursively. A critical point where p
// vanishes to rounding is a (near-)double root and is returned once.
int RolleRoots(const double* p, int n, double lo, double hi, double* roots) {
  if (n == 1) {
    const double r = -p[0] / p[1];
    roots[0] = r;
    return r >= lo && r <= hi ? 1 : 0;
  }
  double dp[kN] = {}, crit[kN];
  for (int i = 1; i <= n; ++i) dp[i - 1] = i * p[i];
  const int num_crit = RolleRoots(dp, n - 1, lo, hi, crit);
  double abs_p[kN + 1];
  for (int i = 0; i <= n; ++i) abs_p[i] = std::abs(p[i]);
  int count = 0;
  double a = lo, fa = Horner(p, n, lo);
  for (int i = 0; i <= num_crit; ++i) {
    const double b = i < num_crit ? crit[i] : hi;
    const double fb = Horner(p, n, b);
    if (fa != 0 && fb != 0 && (fa < 0) != (fb < 0)) {
      roots[count++] = RefineRoot(p, n, a, b);
    } else if (i < num_crit && std::abs(fb) <= 32 * kEps * Horner(abs_p, n, std::abs(b))) {
      if (count == 0 || roots[count - 1] != b) roots[count++] = b;
    }
    a = b;
    fa = fb;
  }
  return count;
}

}  // namespace

int SturmRealRoots(const double* c, int degree, double* roots, bool* well_conditioned) {
  if (well_conditioned) *well_conditioned = true;
  if (degree < 0 || degree > kMaxSturmDegree) {
    throw std::invalid_argument("SturmRealRoots: degree " + std::to_string(degree) +
                                " is outside [0, " + std::to_string(kMaxSturmDegree) + "]");
  }
  for (int i = 0; i <= degree; ++i) {
    if (!std::isfinite(c[i])) return 0;
  }
  const double cmax = MaxAbs(c, degree);
  if (cmax == 0) return 0;
  // Only exactly zero leading coefficients are dropped: a tiny one still has roots, large
  // ones (the five-point's solutions in an ill-suited chart).
  int n = degree;
  while (n > 0 && c[n] == 0) --n;
  if (n == 0) return 0;
  double monic[kN + 1];
  for (int i = 0; i < n; ++i) monic[i] = c[i] / c[n];
  monic[n] = 1.0;
  if (n == 1) {
    roots[0] = -monic[0];
    return 1;
  }
  SturmChain chain;
  chain.Build(monic, n);
  // The counts at +-infinity come from the leading coefficients; the bound only brackets.
  const double bound = RootBound(monic, n);
  if (chain.margin < kReliableMargin) {
    if (well_conditioned) *well_conditioned = false;
    return RolleRoots(monic, n, -bound, bound, roots);
  }
  Isolator iso{chain, monic, n, roots, n};
  iso.Run(-bound, bound, chain.changes_neg_inf, chain.changes_pos_inf, 0);
  return iso.count;
}

}  // namespace twoview
