// Dense active-set QP and the Wu et al. force-closure residual: KKT conditions at the solution,
// agreement with an enumeration of all active sets, gradients against central differences.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "common/error.hpp"
#include "metrics/contact_chain_rule.hpp"
#include "metrics/dense_active_set_qp.hpp"
#include "metrics/force_closure_residual.hpp"
#include "metrics/grasp_map.hpp"
#include "metrics_test_support.hpp"

namespace frogger {
namespace {

// Oracle: the optimum of a strictly convex QP is the best feasible point among the equality-
// constrained minimizers of every subset of constraints (its own active set is one of them).
double enumerate_active_sets(const Eigen::MatrixXd& Q, const Eigen::VectorXd& c,
                             const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(Q.rows()), p = static_cast<int>(A.rows());
  double best = INFINITY;
  for (unsigned mask = 0; mask < (1u << p); ++mask) {
    const int k = __builtin_popcount(mask);
    if (k > n) continue;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + k);
    K.topLeftCorner(n, n) = Q;
    rhs.head(n) = -c;
    int row = n;
    for (int j = 0; j < p; ++j) {
      if (!(mask & (1u << j))) continue;
      K.block(row, 0, 1, n) = A.row(j);
      K.block(0, row, n, 1) = A.row(j).transpose();
      rhs[row] = b[j];
      ++row;
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd x = lu.solve(rhs).head(n);
    if (((A * x - b).array() > 1e-9 * (1.0 + b.cwiseAbs().maxCoeff())).any()) continue;
    best = std::min(best, 0.5 * x.dot(Q * x) + c.dot(x));
  }
  return best;
}

void expect_kkt(const DenseQpResult& r, const Eigen::MatrixXd& Q, const Eigen::VectorXd& c,
                const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double scale) {
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  const Eigen::VectorXd slack = b - A * r.x;
  EXPECT_GE(slack.minCoeff(), -1e-9) << "primal feasibility";
  EXPECT_GE(r.multipliers.minCoeff(), 0.0) << "dual feasibility";
  EXPECT_LT((Q * r.x + c + A.transpose() * r.multipliers).cwiseAbs().maxCoeff(), 1e-8 * scale)
      << "stationarity";
  EXPECT_LT(r.multipliers.cwiseProduct(slack).cwiseAbs().maxCoeff(), 1e-8 * scale)
      << "complementarity";
}

TEST(DenseActiveSetQp, RandomProblemsSatisfyKktAndMatchEnumeration) {
  std::mt19937 rng(1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + trial % 5, p = 3 + trial % 8;
    Eigen::MatrixXd L(n, n), A(p, n);
    Eigen::VectorXd c(n), x0(n);
    for (Eigen::Index k = 0; k < L.size(); ++k) L.data()[k] = gauss(rng);
    for (Eigen::Index k = 0; k < A.size(); ++k) A.data()[k] = gauss(rng);
    for (int k = 0; k < n; ++k) {
      c[k] = 3.0 * gauss(rng);
      x0[k] = gauss(rng);
    }
    const Eigen::MatrixXd Q = L * L.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    // b makes x0 feasible with random slack (some constraints active at the start).
    Eigen::VectorXd b = A * x0;
    for (int j = 0; j < p; ++j) b[j] += (j % 3 == 0) ? 0.0 : std::abs(gauss(rng));
    DenseActiveSetQp qp(n, p);
    const DenseQpResult& r = qp.solve(Q, c, A, b, x0);
    expect_kkt(r, Q, c, A, b, 1.0 + Q.norm() + c.norm());
    const double expected = enumerate_active_sets(Q, c, A, b);
    EXPECT_NEAR(r.objective, expected, 1e-9 * (1.0 + std::abs(expected))) << "trial " << trial;
  }
}

TEST(DenseActiveSetQp, RejectsInfeasibleStartAndBadSizes) {
  DenseActiveSetQp qp(2, 1);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Ones(1, 2);
  EXPECT_EQ(
      qp.solve(Q, Eigen::VectorXd::Zero(2), A, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(2))
          .status,
      QpStatus::kInfeasibleStart);
  EXPECT_THROW(
      qp.solve(Q, Eigen::VectorXd::Zero(3), A, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(2)),
      InputError);
  EXPECT_THROW(DenseActiveSetQp(0, 1), InputError);
}

TEST(ForceClosureResidual, KktAndEnumerationOnSmallGrasps) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 40; ++trial) {
    // 2 contacts with 3- or 4-sided pyramids, or 3 with 3-sided: at most 12 constraints, so
    // at most 4096 active sets to enumerate.
    const int nc = 2 + trial % 2;
    const int ns = nc == 3 ? 3 : 3 + (trial / 2) % 2;
    const FrictionPyramid pyramid(0.3 + 0.02 * trial, ns);
    auto contacts = testing::random_sphere_contacts(rng, nc, 0.05, Eigen::Vector3d(0.0, 0.01, 0.0));
    GraspMapData grasp;
    compute_grasp_map(contacts.p, contacts.n, false, grasp);
    ForceClosureResidual residual(pyramid, nc);
    const ForceClosureResidualResult& r = residual.evaluate(grasp);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    const Eigen::MatrixXd H =
        grasp.G.transpose() * grasp.G +
        kForceClosureRegularization * Eigen::MatrixXd::Identity(3 * nc, 3 * nc);
    EXPECT_NEAR(r.h, r.f.dot(H * r.f), 1e-12 * (1.0 + r.h));
    const double expected =
        enumerate_active_sets(2.0 * H, Eigen::VectorXd::Zero(3 * nc), residual.constraint_matrix(),
                              residual.constraint_bound());
    EXPECT_NEAR(r.h, expected, 1e-8 * (1.0 + expected)) << "trial " << trial;
    // Every contact force pushes with at least unit normal force inside its pyramid.
    const Eigen::VectorXd slack = residual.constraint_bound() - residual.constraint_matrix() * r.f;
    EXPECT_GE(slack.minCoeff(), -1e-9);
  }
}

TEST(ForceClosureResidual, VanishesAtForceClosureAndNotOtherwise) {
  // Four contacts at a regular tetrahedron's vertices on a sphere, mu = 1: force closure, so
  // h_fc is only the regularization term (about 1e-7 |f|^2). All contacts on one cap: no closure.
  const FrictionPyramid pyramid(1.0, 4);
  Eigen::Matrix3Xd u(3, 4);
  u << 1, 1, -1, -1, 1, -1, 1, -1, 1, -1, -1, 1;
  u /= std::sqrt(3.0);
  GraspMapData grasp;
  compute_grasp_map(0.05 * u, -u, false, grasp);
  ForceClosureResidual residual(pyramid, 4);
  const double closed = residual.evaluate(grasp).h;
  EXPECT_LT(closed, 1e-5);
  Eigen::Matrix3Xd cap(3, 4);
  cap << 0.1, -0.1, 0.0, 0.0, 0.0, 0.0, 0.1, -0.1, 1, 1, 1, 1;
  cap.colwise().normalize();
  compute_grasp_map(0.05 * cap, -cap, false, grasp);
  EXPECT_GT(residual.evaluate(grasp).h, 0.1);
}

// dh/dq from dh/dG = 2 G f* f*^T through the sphere map; dh/dp, dh/dn directly.
TEST(ForceClosureResidual, GradientMatchesCentralDifferences) {
  std::mt19937 rng(3);
  const FrictionPyramid pyramid(0.5, 4);
  ForceClosureResidual residual(pyramid, 3);
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 15; ++trial) {
    const auto map = testing::SphereContactMap::random(rng, 3, 12, 0.05);
    const Eigen::VectorXd q = Eigen::VectorXd::Random(12);
    Eigen::Matrix3Xd p, n;
    ContactKinematics kin;
    map.evaluate(q, p, n, &kin);
    GraspMapData grasp;
    compute_grasp_map(p, n, true, grasp);
    const ForceClosureResidualResult& r = residual.evaluate(grasp);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    ContactGradient gradient;
    chain_grasp_map_gradient(grasp, r.dh_dG, &kin, gradient);
    const ContactGradient analytic = gradient;
    const auto h_at = [&](const Eigen::Matrix3Xd& pp, const Eigen::Matrix3Xd& nn) {
      GraspMapData g;
      compute_grasp_map(pp, nn, false, g);
      return residual.evaluate(g).h;
    };
    const double scale = 1.0 + analytic.dh_dq.cwiseAbs().maxCoeff();
    for (int b = 0; b < 12; ++b) {
      Eigen::VectorXd qp = q, qm = q;
      qp[b] += h;
      qm[b] -= h;
      Eigen::Matrix3Xd pp, np, pm, nm;
      map.evaluate(qp, pp, np);
      map.evaluate(qm, pm, nm);
      EXPECT_NEAR(analytic.dh_dq[b], (h_at(pp, np) - h_at(pm, nm)) / (2 * h), 1e-6 * scale)
          << "trial " << trial << " q" << b;
    }
    for (int i = 0; i < 3; ++i) {
      for (int a = 0; a < 3; ++a) {
        Eigen::Matrix3Xd pp = p, pm = p, np = n, nm = n;
        pp(a, i) += h;
        pm(a, i) -= h;
        np(a, i) += h;
        nm(a, i) -= h;
        EXPECT_NEAR(analytic.dh_dp(a, i), (h_at(pp, n) - h_at(pm, n)) / (2 * h), 1e-6 * scale);
        EXPECT_NEAR(analytic.dh_dn(a, i), (h_at(p, np) - h_at(p, nm)) / (2 * h), 1e-6 * scale);
      }
    }
  }
}

TEST(ForceClosureResidual, RejectsBadInputs) {
  const FrictionPyramid pyramid(0.5, 4);
  EXPECT_THROW(ForceClosureResidual(pyramid, 0), InputError);
  ForceClosureResidual residual(pyramid, 2);
  GraspMapData grasp;
  compute_grasp_map(Eigen::Matrix3Xd::Zero(3, 3), Eigen::Matrix3Xd::Identity(3, 3), false, grasp);
  try {
    residual.evaluate(grasp);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("3 contacts"));
  }
}

}  // namespace
}  // namespace frogger
