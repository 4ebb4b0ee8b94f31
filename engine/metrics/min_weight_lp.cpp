#include "metrics/min_weight_lp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.hpp"

namespace frogger {
namespace {

// Rows whose largest entry is below this fraction of the largest entry of the whole system are
// scaled like the whole system, not on their own: an exactly-zero row of W carries rounding noise
// (1e-17) that per-row scaling would blow up into a spurious full-rank row.
constexpr double kNegligibleRowFraction = 1e-6;
// Ratio-test ties (within this, on scaled values of order 1) go to the tie-break rule.
constexpr double kRatioTieTolerance = 1e-12;
// A step this small counts as degenerate and switches pricing to Bland's rule.
constexpr double kDegenerateStep = 1e-12;
// The basis inverse is recomputed from scratch this often to bound update error growth.
constexpr int kRefactorInterval = 24;

}  // namespace

const char* to_string(LpStatus status) {
  switch (status) {
    case LpStatus::kOptimal:
      return "optimal";
    case LpStatus::kInfeasible:
      return "infeasible";
    case LpStatus::kNumericalFailure:
      return "numerical failure";
  }
  return "unknown";
}

MinWeightLp::MinWeightLp(int max_columns, MinWeightLpOptions options) : options_(options) {
  if (max_columns < 1) {
    throw InputError("MinWeightLp: field 'max_columns' must be >= 1, got " +
                     std::to_string(max_columns));
  }
  A_.resize(6, max_columns);
  cost_.reserve(static_cast<size_t>(max_columns) + 6);
  is_basic_.reserve(static_cast<size_t>(max_columns) + 6);
  result_.w.resize(max_columns);
  result_.dl_dW.resize(6, max_columns);
  lu_.setThreshold(1e-12);
}

void MinWeightLp::build_standard_form(const Eigen::Ref<const Matrix6X>& W) {
  m_ = static_cast<int>(W.cols());
  if (m_ > A_.cols()) A_.resize(6, m_);  // grows the capacity once
  const Vector6 centroid = W.rowwise().sum() / static_cast<double>(m_);
  Vector6 row_max;
  for (int r = 0; r < 6; ++r) {
    row_max[r] = std::max((W.row(r).array() - centroid[r]).abs().maxCoeff(), std::abs(centroid[r]));
  }
  const double global_max = row_max.maxCoeff();
  for (int r = 0; r < 6; ++r) {
    double scale = 1.0;
    if (row_max[r] > 0.0 && row_max[r] >= kNegligibleRowFraction * global_max) {
      scale = 1.0 / row_max[r];
    } else if (global_max > 0.0) {
      scale = 1.0 / global_max;
    }
    // Flip rows with negative right-hand side so the all-artificial basis starts feasible.
    row_scale_[r] = (-centroid[r] < 0.0) ? -scale : scale;
    A_.row(r).head(m_) = row_scale_[r] * (W.row(r).array() - centroid[r]).matrix();
    b_[r] = -row_scale_[r] * centroid[r];
  }
  cost_.assign(static_cast<size_t>(m_) + 6, 0.0);
  is_basic_.assign(static_cast<size_t>(m_) + 6, 0);
}

void MinWeightLp::column(int j, Vector6& a) const {
  if (j < m_) {
    a = A_.col(j);
  } else {
    a.setZero();
    a[j - m_] = 1.0;
  }
}

void MinWeightLp::set_basis(const std::array<int, 6>& basis) {
  std::fill(is_basic_.begin(), is_basic_.end(), 0);
  basis_ = basis;
  for (int j : basis_) is_basic_[static_cast<size_t>(j)] = 1;
}

bool MinWeightLp::refactor() {
  Vector6 a;
  for (int i = 0; i < 6; ++i) {
    column(basis_[static_cast<size_t>(i)], a);
    B_.col(i) = a;
  }
  lu_.compute(B_);
  if (!lu_.isInvertible()) return false;
  Binv_ = lu_.inverse();
  x_B_.noalias() = Binv_ * b_;
  return true;
}

void MinWeightLp::compute_duals(Vector6& y) const {
  Vector6 c_B;
  for (int i = 0; i < 6; ++i) c_B[i] = cost_[static_cast<size_t>(basis_[static_cast<size_t>(i)])];
  y.noalias() = Binv_.transpose() * c_B;
}

double MinWeightLp::reduced_cost(int j, const Vector6& y) const {
  const double c = cost_[static_cast<size_t>(j)];
  return j < m_ ? c - y.dot(A_.col(j)) : c - y[j - m_];
}

void MinWeightLp::pivot(int row, int entering, const Vector6& entering_column) {
  Binv_.row(row) /= entering_column[row];
  for (int i = 0; i < 6; ++i) {
    if (i != row) Binv_.row(i) -= entering_column[i] * Binv_.row(row);
  }
  is_basic_[static_cast<size_t>(basis_[static_cast<size_t>(row)])] = 0;
  is_basic_[static_cast<size_t>(entering)] = 1;
  basis_[static_cast<size_t>(row)] = entering;
  ++iterations_;
  if (iterations_ % kRefactorInterval == 0) refactor();
}

MinWeightLp::SimplexOutcome MinWeightLp::run_primal(bool phase_two) {
  // In phase two artificials may not enter, and a basic artificial (a redundant row) must stay
  // at zero: any step that would move it makes it leave at ratio zero instead.
  const int num_candidates = phase_two ? m_ : m_ + 6;
  bool bland = false;
  Vector6 y, a, col;
  while (true) {
    if (iterations_ >= options_.max_iterations) return SimplexOutcome::kIterationLimit;
    compute_duals(y);
    int entering = -1;
    double most_negative = -options_.optimality_tolerance;
    for (int j = 0; j < num_candidates; ++j) {
      if (is_basic_[static_cast<size_t>(j)]) continue;
      const double d = reduced_cost(j, y);
      if (d < -options_.optimality_tolerance) {
        if (bland) {  // smallest improving index
          entering = j;
          break;
        }
        if (d < most_negative) {
          most_negative = d;
          entering = j;
        }
      }
    }
    if (entering < 0) return SimplexOutcome::kOptimal;

    column(entering, a);
    col.noalias() = Binv_ * a;
    int leaving_row = -1;
    double step = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 6; ++i) {
      const double alpha = col[i];
      const int basic = basis_[static_cast<size_t>(i)];
      double ratio;
      if (phase_two && basic >= m_) {
        if (std::abs(alpha) <= options_.pivot_tolerance) continue;
        ratio = 0.0;
      } else {
        if (alpha <= options_.pivot_tolerance) continue;
        ratio = std::max(x_B_[i], 0.0) / alpha;
      }
      bool take = false;
      if (leaving_row < 0 || ratio < step - kRatioTieTolerance) {
        take = true;
      } else if (ratio <= step + kRatioTieTolerance) {
        take = bland ? basic < basis_[static_cast<size_t>(leaving_row)]
                     : std::abs(alpha) > std::abs(col[leaving_row]);
      }
      if (take) {
        leaving_row = i;
        step = ratio;
      }
    }
    if (leaving_row < 0) return SimplexOutcome::kUnbounded;

    x_B_ -= step * col;
    x_B_[leaving_row] = step;
    pivot(leaving_row, entering, col);
    bland = step <= kDegenerateStep;
  }
}

MinWeightLp::SimplexOutcome MinWeightLp::run_dual() {
  Vector6 y, a, col;
  while (true) {
    if (iterations_ >= options_.max_iterations) return SimplexOutcome::kIterationLimit;
    int leaving_row = -1;
    double most_negative = -options_.feasibility_tolerance;
    for (int i = 0; i < 6; ++i) {
      if (x_B_[i] < most_negative) {
        most_negative = x_B_[i];
        leaving_row = i;
      }
    }
    if (leaving_row < 0) return SimplexOutcome::kOptimal;
    if (basis_[static_cast<size_t>(leaving_row)] >= m_) return SimplexOutcome::kSingular;

    compute_duals(y);
    int entering = -1;
    double best_ratio = std::numeric_limits<double>::infinity();
    double best_alpha = 0.0;
    for (int j = 0; j < m_; ++j) {
      if (is_basic_[static_cast<size_t>(j)]) continue;
      const double alpha = Binv_.row(leaving_row).dot(A_.col(j));
      if (alpha >= -options_.pivot_tolerance) continue;
      const double ratio = std::max(reduced_cost(j, y), 0.0) / -alpha;
      if (ratio < best_ratio - kRatioTieTolerance ||
          (ratio <= best_ratio + kRatioTieTolerance && -alpha > best_alpha)) {
        best_ratio = ratio;
        best_alpha = -alpha;
        entering = j;
      }
    }
    if (entering < 0) return SimplexOutcome::kUnbounded;  // primal infeasible from here

    column(entering, a);
    col.noalias() = Binv_ * a;
    const double step = x_B_[leaving_row] / col[leaving_row];
    x_B_ -= step * col;
    x_B_[leaving_row] = step;
    pivot(leaving_row, entering, col);
  }
}

bool MinWeightLp::drive_out_artificials() {
  Vector6 a, col;
  for (int i = 0; i < 6; ++i) {
    if (basis_[static_cast<size_t>(i)] < m_) continue;
    int best = -1;
    double best_alpha = options_.pivot_tolerance;
    for (int j = 0; j < m_; ++j) {
      if (is_basic_[static_cast<size_t>(j)]) continue;
      const double alpha = std::abs(Binv_.row(i).dot(A_.col(j)));
      if (alpha > best_alpha) {
        best_alpha = alpha;
        best = j;
      }
    }
    if (best < 0) continue;  // redundant row: its artificial stays basic at zero
    column(best, a);
    col.noalias() = Binv_ * a;
    const double step = x_B_[i] / col[i];
    x_B_ -= step * col;
    x_B_[i] = step;
    pivot(i, best, col);
  }
  return refactor();
}

bool MinWeightLp::basis_primal_feasible() const {
  for (int i = 0; i < 6; ++i) {
    const bool artificial = basis_[static_cast<size_t>(i)] >= m_;
    if (artificial ? std::abs(x_B_[i]) > options_.feasibility_tolerance
                   : x_B_[i] < -options_.feasibility_tolerance) {
      return false;
    }
  }
  return true;
}

bool MinWeightLp::basis_dual_feasible() {
  Vector6 y;
  compute_duals(y);
  for (int j = 0; j < m_; ++j) {
    if (!is_basic_[static_cast<size_t>(j)] && reduced_cost(j, y) < -options_.optimality_tolerance) {
      return false;
    }
  }
  return true;
}

void MinWeightLp::fail(LpStatus status) {
  result_.status = status;
  result_.l = std::numeric_limits<double>::quiet_NaN();
  result_.lambda = result_.l;
  result_.w.setZero();
  result_.nu.setZero();
  result_.dl_dW.setZero();
}

bool MinWeightLp::solve_warm() {
  if (!has_warm_basis_ || warm_m_ != m_) return false;
  set_basis(warm_basis_);
  for (size_t j = 0; j < cost_.size(); ++j) cost_[j] = static_cast<int>(j) < m_ ? 1.0 : 0.0;
  if (!refactor()) return false;
  for (int i = 0; i < 6; ++i) {
    if (basis_[static_cast<size_t>(i)] >= m_ &&
        std::abs(x_B_[i]) > options_.feasibility_tolerance) {
      return false;
    }
  }
  if (!basis_primal_feasible()) {
    // Degenerate basics pushed slightly negative by the change of W: a few dual pivots fix it.
    if (!basis_dual_feasible() || run_dual() != SimplexOutcome::kOptimal) return false;
  }
  return run_primal(true) == SimplexOutcome::kOptimal;
}

bool MinWeightLp::solve_cold() {
  std::array<int, 6> artificials;
  for (int i = 0; i < 6; ++i) artificials[static_cast<size_t>(i)] = m_ + i;
  set_basis(artificials);
  Binv_.setIdentity();
  x_B_ = b_;
  for (size_t j = 0; j < cost_.size(); ++j) cost_[j] = static_cast<int>(j) < m_ ? 0.0 : 1.0;
  if (run_primal(false) != SimplexOutcome::kOptimal || !refactor()) {
    fail(LpStatus::kNumericalFailure);
    return false;
  }
  double infeasibility = 0.0;
  for (int i = 0; i < 6; ++i) {
    if (basis_[static_cast<size_t>(i)] >= m_) infeasibility += std::abs(x_B_[i]);
  }
  if (infeasibility > 10.0 * options_.feasibility_tolerance) {
    fail(LpStatus::kInfeasible);
    return false;
  }
  if (!drive_out_artificials()) {
    fail(LpStatus::kNumericalFailure);
    return false;
  }
  for (size_t j = 0; j < cost_.size(); ++j) cost_[j] = static_cast<int>(j) < m_ ? 1.0 : 0.0;
  if (run_primal(true) != SimplexOutcome::kOptimal) {
    fail(LpStatus::kNumericalFailure);
    return false;
  }
  return true;
}

void MinWeightLp::finish_optimal() {
  // Recompute the basic solution from a fresh factorization, then confirm optimality; a few
  // extra pivots may be needed when the updated inverse had drifted.
  for (int round = 0; round < 3; ++round) {
    if (!refactor()) break;
    if (!basis_primal_feasible()) {
      if (!basis_dual_feasible() || run_dual() != SimplexOutcome::kOptimal) break;
      continue;
    }
    if (!basis_dual_feasible()) {
      if (run_primal(true) != SimplexOutcome::kOptimal) break;
      continue;
    }
    result_.status = LpStatus::kOptimal;
    result_.w.setZero();
    double sum_u = 0.0;
    for (int i = 0; i < 6; ++i) {
      const int j = basis_[static_cast<size_t>(i)];
      if (j >= m_) continue;
      const double u = std::max(x_B_[i], 0.0);
      result_.w[j] = u;
      sum_u += u;
    }
    const double m = static_cast<double>(m_);
    result_.l = (1.0 - sum_u) / m;
    result_.lambda = result_.l;
    result_.w.array() += result_.l;
    Vector6 y;
    compute_duals(y);
    // y is dV/db of the scaled min-cost LP; unscale it, and dl*/dW = (1/m) y_unscaled w*^T.
    result_.nu = row_scale_.cwiseProduct(y) / m;
    result_.dl_dW.noalias() = result_.nu * result_.w.transpose();
    warm_basis_ = basis_;
    warm_m_ = m_;
    has_warm_basis_ = true;
    return;
  }
  fail(LpStatus::kNumericalFailure);
}

const MinWeightResult& MinWeightLp::solve(const Eigen::Ref<const Matrix6X>& W, bool warm_start) {
  if (W.cols() < 1) throw InputError("MinWeightLp::solve: field 'W' has no columns");
  if (!W.allFinite()) throw InputError("MinWeightLp::solve: field 'W' has non-finite entries");
  build_standard_form(W);
  result_.w.resize(m_);
  result_.dl_dW.resize(6, m_);
  iterations_ = 0;
  result_.used_warm_start = warm_start && solve_warm();
  if (!result_.used_warm_start) {
    iterations_ = 0;
    if (!solve_cold()) {
      result_.iterations = iterations_;
      return result_;
    }
  }
  finish_optimal();
  result_.iterations = iterations_;
  return result_;
}

}  // namespace frogger
