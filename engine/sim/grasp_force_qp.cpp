#include "sim/grasp_force_qp.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"

namespace frogger {
namespace {

constexpr double kPi = 3.14159265358979323846;

int checked_constraints(int nc, int nj, int ns) {
  require(nc >= 1 && nj >= 0, "GraspForceQp: need >= 1 contact and >= 0 joints (got " + std::to_string(nc) + ", " +
                                  std::to_string(nj) + ")");
  require(ns >= 3, "GraspForceQp: pyramid_edges must be >= 3 (got " + std::to_string(ns) + ")");
  return nc * ns + nc + 2 * nj + 1;
}

// The messages are built only on failure: solve() runs every control step and must not allocate.
void require_parameter(bool ok, const char* field, double value) {
  if (!ok) throw InputError(std::string("GraspForceQpParameters.") + field + ": out of range (got " + std::to_string(value) + ")");
}

}  // namespace

GraspForceQp::GraspForceQp(int num_contacts, int num_joints, int pyramid_edges)
    : nc_(num_contacts),
      nj_(num_joints),
      ns_(pyramid_edges),
      n_(3 * num_contacts + 1),
      p_(checked_constraints(num_contacts, num_joints, pyramid_edges)),
      SG_(6, 3 * num_contacts),
      Sw_(6),
      Q_(n_, n_),
      c_(n_),
      C_(p_, n_),
      d_(p_),
      x0_(n_),
      torque_(num_joints),
      p_free_(num_contacts * pyramid_edges + num_contacts),
      Q_free_(3 * num_contacts, 3 * num_contacts),
      C_free_(p_free_, 3 * num_contacts),
      qp_free_(3 * num_contacts, p_free_),
      qp_(n_, p_) {
  result_.f.resize(3 * nc_);
}

const GraspForceQpResult& GraspForceQp::solve(const Eigen::Ref<const Eigen::MatrixXd>& G,
                                              const Eigen::Ref<const Eigen::VectorXd>& w_des,
                                              const Eigen::Ref<const Eigen::MatrixXd>& A,
                                              const Eigen::Ref<const Eigen::VectorXd>& tau0,
                                              const GraspForceQpParameters& o, bool full_problem) {
  const int m = 3 * nc_;
  if (G.rows() != 6 || G.cols() != m || w_des.size() != 6 || A.rows() != nj_ || A.cols() != m || tau0.size() != nj_) {
    throw InputError("GraspForceQp::solve: 'G', 'w_des', 'A', 'tau0' must be 6x" + std::to_string(m) + ", 6, " +
                     std::to_string(nj_) + "x" + std::to_string(m) + ", " + std::to_string(nj_));
  }
  require_parameter(std::isfinite(o.friction_coefficient) && o.friction_coefficient > 0.0, "friction_coefficient",
                    o.friction_coefficient);
  require_parameter(o.pyramid_edges == ns_, "pyramid_edges", o.pyramid_edges);
  require_parameter(std::isfinite(o.min_normal_force) && o.min_normal_force >= 0.0, "min_normal_force",
                    o.min_normal_force);
  require_parameter(std::isfinite(o.torque_limit) && o.torque_limit > 0.0, "torque_limit", o.torque_limit);
  require_parameter(std::isfinite(o.torque_length) && o.torque_length > 0.0, "torque_length", o.torque_length);
  require_parameter(std::isfinite(o.regularization) && o.regularization > 0.0, "regularization", o.regularization);
  require_parameter(std::isfinite(o.slack_penalty) && o.slack_penalty > 0.0, "slack_penalty", o.slack_penalty);

  // Objective over x = [f; s].
  SG_ = G;
  SG_.bottomRows<3>() /= o.torque_length;
  Sw_ = w_des;
  Sw_.tail<3>() /= o.torque_length;
  Q_.setZero();
  Q_.topLeftCorner(m, m).noalias() = SG_.transpose() * SG_;
  Q_.topLeftCorner(m, m).diagonal().array() += o.regularization;
  Q_(m, m) = o.slack_penalty;
  c_.head(m).noalias() = -SG_.transpose() * Sw_;
  c_[m] = o.slack_penalty;

  // Constraints C x ≤ d.
  C_.setZero();
  d_.setZero();
  int row = 0;
  const double inner = o.friction_coefficient * std::cos(kPi / ns_);
  for (int i = 0; i < nc_; ++i) {
    for (int k = 0; k < ns_; ++k, ++row) {
      const double phi = 2.0 * kPi * (k + 0.5) / ns_;
      C_(row, 3 * i) = std::cos(phi);
      C_(row, 3 * i + 1) = std::sin(phi);
      C_(row, 3 * i + 2) = -inner;
    }
  }
  for (int i = 0; i < nc_; ++i, ++row) {
    C_(row, 3 * i + 2) = -1.0;
    d_[row] = -o.min_normal_force;
  }
  for (int j = 0; j < nj_; ++j) {
    C_.block(row, 0, 1, m) = A.row(j);
    C_(row, m) = -1.0;
    d_[row++] = o.torque_limit - tau0[j];
    C_.block(row, 0, 1, m) = -A.row(j);
    C_(row, m) = -1.0;
    d_[row++] = o.torque_limit + tau0[j];
  }
  C_(row, m) = -1.0;  // s ≥ 0

  // Feasible start: every contact pushes with f_min along its normal; s covers the torques.
  x0_.setZero();
  for (int i = 0; i < nc_; ++i) x0_[3 * i + 2] = o.min_normal_force;
  torque_.noalias() = A * x0_.head(m);
  torque_ += tau0;
  double excess = 0.0;
  for (int j = 0; j < nj_; ++j) excess = std::max(excess, std::abs(torque_[j]) - o.torque_limit);
  x0_[m] = excess > 0.0 ? excess * (1.0 + 1e-12) + 1e-12 : 0.0;

  // Pass 1: friction and normal-force rows only (the first p_free_ rows, first m columns).
  if (!full_problem) {
    // Copies into workspaces of their own (a block would make Eigen's Ref copy it on the heap).
    Q_free_ = Q_.topLeftCorner(m, m);
    C_free_ = C_.topLeftCorner(p_free_, m);
    const DenseQpResult& r = qp_free_.solve(Q_free_, c_.head(m), C_free_, d_.head(p_free_), x0_.head(m));
    torque_.noalias() = A * r.x;
    torque_ += tau0;
    bool within = true;
    for (int j = 0; j < nj_; ++j) within = within && std::abs(torque_[j]) <= o.torque_limit;
    if (within && r.status == QpStatus::kOptimal) {
      result_.status = r.status;
      result_.f = r.x;
      result_.torque_excess = 0.0;
      result_.objective = r.objective;
      result_.iterations = r.iterations;
      result_.used_full_problem = false;
      return result_;
    }
  }
  const DenseQpResult& r = qp_.solve(Q_, c_, C_, d_, x0_);
  result_.status = r.status;
  result_.f = r.x.head(m);
  result_.torque_excess = r.x[m];
  result_.objective = r.objective;
  result_.iterations = r.iterations;
  result_.used_full_problem = true;
  return result_;
}

}  // namespace frogger
