#pragma once
// The min-weight metric (method.md section 3) as a small dense LP with its own simplex:
//
//     l*(W) = max_{w, l} l   s.t.  W w = 0,  1^T w = 1,  w_j >= l.
//
// Substituting w = u + l 1 (u >= 0) and eliminating l = (1 - 1^T u)/m leaves the standard form
//     min 1^T u   s.t.  (W - c 1^T) u = -c,  u >= 0,      c = W 1 / m (column centroid),
// with 6 rows and m columns, solved by a two-phase revised simplex (explicit 6x6 basis inverse,
// refactorized periodically). The pyramid makes this LP structurally degenerate, so pricing is
// Dantzig's rule that falls back to Bland's rule during degenerate stretches (no cycling).
//
// Sign: when W has rank 6, l* > 0 exactly when the origin is interior to conv(columns of W)
// (force closure). With lower rank the hull is flat and l* > 0 only means the origin is in its
// relative interior (e.g. an antipodal two-finger grasp), so check the rank where that matters.

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <vector>

#include "metrics/grasp_map.hpp"

namespace frogger {

enum class LpStatus {
  kOptimal,
  /// The origin is not in the affine hull of the columns of W (e.g. W of too low rank): no
  /// weights sum to one and balance.
  kInfeasible,
  /// Iteration limit or singular basis: should not happen on sane input; treat as no metric.
  kNumericalFailure,
};

const char* to_string(LpStatus status);

struct MinWeightLpOptions {
  double feasibility_tolerance = 1e-9;  ///< on basic values of the row-scaled system
  double optimality_tolerance = 1e-10;  ///< on reduced costs (costs are 1)
  double pivot_tolerance = 1e-9;        ///< smallest accepted pivot magnitude
  int max_iterations = 2000;            ///< per solve, all phases together
};

/// Solution of one min-weight LP. Vectors are sized m; valid while the solver lives.
struct MinWeightResult {
  LpStatus status = LpStatus::kNumericalFailure;
  double l = 0.0;                  ///< l* (NaN unless optimal); l* <= 1/m, m l* is normalized
  Eigen::VectorXd w;               ///< optimal weights w* (m), sum 1, w_j >= l*
  Eigen::Matrix<double, 6, 1> nu;  ///< multipliers of W w = 0 (convention: dl*/dW = nu w*^T)
  double lambda = 0.0;             ///< multiplier of 1^T w = 1; equals l* (l* is homogeneous)
  Matrix6X dl_dW;                  ///< 6 x m gradient nu w*^T (a subgradient at degenerate optima)
  int iterations = 0;              ///< simplex pivots of this solve
  bool used_warm_start = false;    ///< true when the previous basis was reused
};

/// Solver workspace: owns every buffer, so steady-state solves do not allocate. Not thread-safe;
/// use one per thread. Warm starts reuse the optimal basis of the previous successful solve with
/// the same number of columns (the refiner's W changes slowly between calls).
class MinWeightLp {
 public:
  explicit MinWeightLp(int max_columns = 64, MinWeightLpOptions options = {});

  /// Solves for W (6 x m, m >= 1, finite; throws InputError naming 'W' otherwise). With
  /// warm_start, starts from the last optimal basis when it is still usable, else cold.
  const MinWeightResult& solve(const Eigen::Ref<const Matrix6X>& W, bool warm_start = false);

  const MinWeightResult& result() const { return result_; }
  /// Forget the stored basis (the next warm-started solve runs cold).
  void clear_warm_start() { has_warm_basis_ = false; }

 private:
  enum class SimplexOutcome { kOptimal, kUnbounded, kIterationLimit, kSingular };
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  void build_standard_form(const Eigen::Ref<const Matrix6X>& W);
  void set_basis(const std::array<int, 6>& basis);
  bool refactor();
  void column(int j, Vector6& a) const;
  void compute_duals(Vector6& y) const;
  double reduced_cost(int j, const Vector6& y) const;
  void pivot(int row, int entering, const Vector6& entering_column);
  SimplexOutcome run_primal(bool phase_two);
  SimplexOutcome run_dual();
  bool drive_out_artificials();
  bool basis_primal_feasible() const;
  bool basis_dual_feasible();
  bool solve_cold();
  bool solve_warm();
  void finish_optimal();
  void fail(LpStatus status);

  MinWeightLpOptions options_;
  int m_ = 0;
  Matrix6X A_;                  // row-scaled W - c 1^T (6 x capacity)
  Vector6 b_;                   // row-scaled -c, made >= 0 by the row signs
  Vector6 row_scale_;           // signed scale of each row: scaled = row_scale * original
  std::vector<double> cost_;    // m + 6: structurals then one artificial per row
  std::vector<char> is_basic_;  // m + 6
  std::array<int, 6> basis_{};
  Matrix6 B_;
  Matrix6 Binv_;
  Vector6 x_B_;
  Eigen::FullPivLU<Matrix6> lu_;
  int iterations_ = 0;
  bool has_warm_basis_ = false;
  int warm_m_ = 0;
  std::array<int, 6> warm_basis_{};
  MinWeightResult result_;
};

}  // namespace frogger
