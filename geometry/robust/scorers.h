// Scorers of the robust loop: the loss of one datum from its squared residual, capped by the
// loop at cap_sq(). MSAC is the truncated quadratic; a marginalising scorer (MAGSAC++-style)
// plugs in the same way with a smooth loss of the capped residual.
#pragma once

namespace twoview {

class MsacScorer {
 public:
  explicit MsacScorer(double threshold) : thr_sq_(threshold * threshold) {}
  // Residuals are evaluated as min(r^2, cap_sq()); the loss of an outlier is max_loss().
  double cap_sq() const { return thr_sq_; }
  double max_loss() const { return thr_sq_; }
  double Loss(double capped_sq) const { return capped_sq; }
  bool IsInlier(double r_sq) const { return r_sq < thr_sq_; }

 private:
  double thr_sq_;
};

}  // namespace twoview
