#include "metrics/dense_active_set_qp.hpp"

#include <algorithm>
#include <string>

#include "common/error.hpp"

namespace frogger {
namespace {

constexpr double kFeasibilityTolerance = 1e-9;
constexpr double kMultiplierTolerance = 1e-12;
constexpr double kDirectionTolerance = 1e-14;
constexpr double kDependentRateFraction = 1e-12;

}  // namespace

DenseActiveSetQp::DenseActiveSetQp(int num_variables, int num_constraints)
    : n_(num_variables),
      p_(num_constraints),
      in_working_set_(static_cast<size_t>(std::max(num_constraints, 0)), 0),
      kkt_(num_variables + num_constraints, num_variables + num_constraints),
      rhs_(num_variables + num_constraints),
      solution_(num_variables + num_constraints),
      step_(num_variables),
      lu_(num_variables + num_constraints) {
  if (num_variables < 1 || num_constraints < 0) {
    throw InputError("DenseActiveSetQp: need >= 1 variable and >= 0 constraints, got " +
                     std::to_string(num_variables) + " and " + std::to_string(num_constraints));
  }
  result_.x.resize(n_);
  result_.multipliers.resize(p_);
}

const DenseQpResult& DenseActiveSetQp::solve(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                             const Eigen::Ref<const Eigen::VectorXd>& c,
                                             const Eigen::Ref<const Eigen::MatrixXd>& A,
                                             const Eigen::Ref<const Eigen::VectorXd>& b,
                                             const Eigen::Ref<const Eigen::VectorXd>& x0) {
  if (Q.rows() != n_ || Q.cols() != n_ || c.size() != n_ || A.rows() != p_ || A.cols() != n_ ||
      b.size() != p_ || x0.size() != n_) {
    throw InputError("DenseActiveSetQp::solve: fields 'Q', 'c', 'A', 'b', 'x0' must be " +
                     std::to_string(n_) + "x" + std::to_string(n_) + ", " + std::to_string(n_) +
                     ", " + std::to_string(p_) + "x" + std::to_string(n_) + ", " +
                     std::to_string(p_) + ", " + std::to_string(n_));
  }
  DenseQpResult& r = result_;
  r.x = x0;
  r.multipliers.setZero();
  r.iterations = 0;
  for (int j = 0; j < p_; ++j) {
    if (A.row(j).dot(r.x) > b[j] + kFeasibilityTolerance * (1.0 + std::abs(b[j]))) {
      r.status = QpStatus::kInfeasibleStart;
      r.objective = 0.5 * r.x.dot(Q * r.x) + c.dot(r.x);
      return r;
    }
  }
  std::fill(in_working_set_.begin(), in_working_set_.end(), 0);
  const int max_iterations = 10 * (n_ + p_) + 20;
  // True when x already minimizes the objective on the current working set (after a full step),
  // so the multipliers of the last subproblem are those of x: avoids chasing rounding noise in
  // the step of an ill-conditioned Q.
  bool at_subspace_minimum = false;
  r.status = QpStatus::kIterationLimit;
  while (r.iterations < max_iterations) {
    ++r.iterations;
    if (!at_subspace_minimum) {
      // KKT of min 1/2 x^T Q x + c^T x s.t. A_S x = b_S, with mu_j = 0 rows for j outside S.
      kkt_.setZero();
      kkt_.topLeftCorner(n_, n_) = Q;
      rhs_.head(n_) = -c;
      for (int j = 0; j < p_; ++j) {
        if (in_working_set_[static_cast<size_t>(j)]) {
          kkt_.block(n_ + j, 0, 1, n_) = A.row(j);
          kkt_.block(0, n_ + j, n_, 1) = A.row(j).transpose();
          rhs_[n_ + j] = b[j];
        } else {
          kkt_(n_ + j, n_ + j) = 1.0;
          rhs_[n_ + j] = 0.0;
        }
      }
      lu_.compute(kkt_);
      solution_.noalias() = lu_.solve(rhs_);
      step_ = solution_.head(n_) - r.x;
    }
    if (at_subspace_minimum || step_.norm() <= kDirectionTolerance * (1.0 + r.x.norm())) {
      int most_negative = -1;
      double most_negative_value = -kMultiplierTolerance;
      for (int j = 0; j < p_; ++j) {
        if (in_working_set_[static_cast<size_t>(j)] && solution_[n_ + j] < most_negative_value) {
          most_negative_value = solution_[n_ + j];
          most_negative = j;
        }
      }
      if (most_negative < 0) {
        r.status = QpStatus::kOptimal;
        break;
      }
      in_working_set_[static_cast<size_t>(most_negative)] = 0;
      at_subspace_minimum = false;
      continue;
    }
    double alpha = 1.0;
    int blocking = -1;
    for (int j = 0; j < p_; ++j) {
      if (in_working_set_[static_cast<size_t>(j)]) continue;
      const double rate = A.row(j).dot(step_);
      // Constraints dependent on the working set move at rounding-noise rates; skip them so the
      // working set stays linearly independent and the KKT matrix nonsingular.
      if (rate <= kDependentRateFraction * A.row(j).norm() * step_.norm()) continue;
      const double slack = std::max(b[j] - A.row(j).dot(r.x), 0.0);
      if (slack < alpha * rate) {
        alpha = slack / rate;
        blocking = j;
      }
    }
    r.x += alpha * step_;
    if (blocking >= 0) {
      in_working_set_[static_cast<size_t>(blocking)] = 1;
      at_subspace_minimum = false;
    } else {
      at_subspace_minimum = true;
    }
  }
  for (int j = 0; j < p_; ++j) {
    r.multipliers[j] =
        in_working_set_[static_cast<size_t>(j)] ? std::max(solution_[n_ + j], 0.0) : 0.0;
  }
  r.objective = 0.5 * r.x.dot(Q * r.x) + c.dot(r.x);
  return r;
}

}  // namespace frogger
