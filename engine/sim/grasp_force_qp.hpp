#pragma once
// The contact-force QP of the paper's grasp controller (method.md §10), solved every control
// step:
//
//   min_{f, s}  1/2 ‖S (G f − w_des)‖² + ε/2 ‖f‖²  +  ρ s + ρ/2 s²
//   s.t.  per contact i (f_i = (f_x, f_y, f_n) in its contact frame, n the inward normal):
//           cos φ_k f_x + sin φ_k f_y ≤ μ cos(π/ns) f_n,  φ_k = 2π (k + 1/2) / ns   (k < ns)
//             — the ns facets of the pyramid spanned by the ns edges (μ cos 2πk/ns,
//               μ sin 2πk/ns, 1): an inner approximation of the Coulomb cone;
//           f_n ≥ f_min;
//         per hand joint j:  |A_j f + τ0_j| ≤ τ_max + s,   s ≥ 0.
//
// G (6 × 3nc) maps the contact-frame forces to the wrench they exert on the object (force,
// torque about its centre of mass); A (nj × 3nc) to the joint torques that produce them
// (J_hᵀ R); τ0 the rest of the commanded torque. S = diag(1, 1, 1, 1/L, 1/L, 1/L) weighs torque
// residuals by a length L of the object. The scalar slack s makes the torque limits an exact
// penalty, so the problem always has a feasible start (f_i = f_min n_i, s = the largest
// violation): when no force meets the limits, s > 0 says by how much they are exceeded.
// Solved by DenseActiveSetQp (engine/metrics) on workspaces sized once, in two passes: first
// without the torque rows and the slack (a problem a third the size); when that minimizer keeps
// every torque within its limit it is also the full problem's (a relaxation's minimizer that is
// feasible is optimal), else the full problem is solved.

#include <Eigen/Core>

#include "metrics/dense_active_set_qp.hpp"

namespace frogger {

struct GraspForceQpParameters {
  double friction_coefficient = 0.5;  ///< μ
  int pyramid_edges = 4;              ///< ns ≥ 3
  double min_normal_force = 0.0;      ///< f_min ≥ 0 (N)
  double torque_limit = 1.0;          ///< τ_max > 0 (N m)
  double torque_length = 0.05;        ///< L > 0 (m)
  double regularization = 1e-6;       ///< ε > 0
  double slack_penalty = 1e4;         ///< ρ > 0
};

struct GraspForceQpResult {
  QpStatus status = QpStatus::kIterationLimit;
  Eigen::VectorXd f;          ///< 3 nc contact-frame forces (f_x, f_y, f_n) per contact
  double torque_excess = 0.0; ///< s: how far the torque limits had to be exceeded (N m)
  double objective = 0.0;
  int iterations = 0;
  bool used_full_problem = false;  ///< the torque rows were needed (or asked for)
};

class GraspForceQp {
 public:
  /// Workspace for nc contacts and nj joints. InputError unless nc ≥ 1, nj ≥ 0, ns ≥ 3.
  GraspForceQp(int num_contacts, int num_joints, int pyramid_edges);

  int num_contacts() const { return nc_; }
  int num_joints() const { return nj_; }
  int num_constraints() const { return p_; }

  /// Builds and solves the QP. G: 6 × 3nc, w_des: 6, A: nj × 3nc, tau0: nj. InputError for
  /// sizes or parameters out of range (and a pyramid_edges other than the constructor's).
  /// `full_problem` solves with the torque rows even when the relaxation would do (tests).
  const GraspForceQpResult& solve(const Eigen::Ref<const Eigen::MatrixXd>& G,
                                  const Eigen::Ref<const Eigen::VectorXd>& w_des,
                                  const Eigen::Ref<const Eigen::MatrixXd>& A,
                                  const Eigen::Ref<const Eigen::VectorXd>& tau0,
                                  const GraspForceQpParameters& parameters, bool full_problem = false);

  /// The QP's data as built by the last solve() (x = [f; s]), for tests and oracles:
  /// min 1/2 xᵀ Q x + cᵀ x s.t. C x ≤ d.
  const Eigen::MatrixXd& Q() const { return Q_; }
  const Eigen::VectorXd& c() const { return c_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::VectorXd& d() const { return d_; }

 private:
  int nc_;
  int nj_;
  int ns_;
  int n_;
  int p_;
  Eigen::MatrixXd SG_;
  Eigen::VectorXd Sw_;
  Eigen::MatrixXd Q_;
  Eigen::VectorXd c_;
  Eigen::MatrixXd C_;
  Eigen::VectorXd d_;
  Eigen::VectorXd x0_;
  Eigen::VectorXd torque_;
  int p_free_;
  Eigen::MatrixXd Q_free_, C_free_;
  DenseActiveSetQp qp_free_;
  DenseActiveSetQp qp_;
  GraspForceQpResult result_;
};

}  // namespace frogger
