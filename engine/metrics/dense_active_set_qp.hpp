#pragma once
// Small dense strictly convex QP by the primal active-set method (Nocedal & Wright, Alg. 16.3):
//
//     min_x  1/2 x^T Q x + c^T x   s.t.  A x <= b,        Q symmetric positive definite,
//
// started from a feasible point. Each iteration solves the equality-constrained subproblem on the
// working set through one fixed-size KKT system (inactive multipliers pinned to zero), so the
// buffers never change size and repeated solves do not allocate.

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

namespace frogger {

enum class QpStatus { kOptimal, kIterationLimit, kInfeasibleStart };

struct DenseQpResult {
  QpStatus status = QpStatus::kIterationLimit;
  Eigen::VectorXd x;            ///< minimizer (n)
  Eigen::VectorXd multipliers;  ///< p, >= 0: Q x + c + A^T multipliers = 0 at the optimum
  double objective = 0.0;       ///< 1/2 x^T Q x + c^T x
  int iterations = 0;
};

class DenseActiveSetQp {
 public:
  /// Workspace for n variables and p constraints.
  DenseActiveSetQp(int num_variables, int num_constraints);

  /// Solves from the feasible point x0 (A x0 <= b within 1e-9 (1 + |b|), else kInfeasibleStart).
  const DenseQpResult& solve(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                             const Eigen::Ref<const Eigen::VectorXd>& c,
                             const Eigen::Ref<const Eigen::MatrixXd>& A,
                             const Eigen::Ref<const Eigen::VectorXd>& b,
                             const Eigen::Ref<const Eigen::VectorXd>& x0);

 private:
  int n_;
  int p_;
  std::vector<char> in_working_set_;
  Eigen::MatrixXd kkt_;
  Eigen::VectorXd rhs_;
  Eigen::VectorXd solution_;
  Eigen::VectorXd step_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  DenseQpResult result_;
};

}  // namespace frogger
