// Min-weight LP: against GLPK's simplex on > 1000 instances, Theorem 1's sign property
// against qhull's epsilon, warm starts, gradients against central differences, bad inputs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "common/error.hpp"
#include "glpk_oracle.hpp"
#include "lp_instances.hpp"
#include "metrics/contact_chain_rule.hpp"
#include "metrics/ferrari_canny.hpp"
#include "metrics/min_weight_lp.hpp"
#include "metrics/wrench_matrix.hpp"
#include "metrics_test_support.hpp"

namespace frogger {
namespace {

using ::testing::HasSubstr;

void expect_primal_feasible(const MinWeightResult& r, const Matrix6X& W, const std::string& tag) {
  const double scale = std::max(1.0, W.cwiseAbs().maxCoeff());
  EXPECT_LT((W * r.w).cwiseAbs().maxCoeff(), 1e-9 * scale) << tag;
  EXPECT_NEAR(r.w.sum(), 1.0, 1e-12) << tag;
  EXPECT_GE(r.w.minCoeff(), r.l - 1e-12) << tag;
  EXPECT_LE(r.l, 1.0 / static_cast<double>(W.cols()) + 1e-15) << tag;
}

TEST(MinWeightLp, MatchesGlpkOnOverAThousandInstances) {
  const auto instances = testing::oracle_instances(2024);
  ASSERT_GE(instances.size(), 1000u);
  MinWeightLp solver;
  std::map<std::string, int> optimal_count, infeasible_count, positive_count;
  double worst = 0.0;
  for (size_t k = 0; k < instances.size(); ++k) {
    const auto& inst = instances[k];
    const std::string tag = inst.family + " #" + std::to_string(k);
    // GLPK's double simplex with tight tolerances (1e-10). Its exact (rational) simplex is not
    // used: on this formulation it stopped at vertices that are neither optimal nor balanced
    // (residual ||W w|| ~ 5e-10 where ours and GLPK's double simplex reach 1e-15), and it is slow.
    const testing::GlpkSolution oracle = testing::glpk_min_weight(inst.W);
    const MinWeightResult& r = solver.solve(inst.W);
    if (!oracle.feasible) {
      EXPECT_EQ(r.status, LpStatus::kInfeasible) << tag << " l " << r.l;
      ++infeasible_count[inst.family];
      continue;
    }
    ASSERT_TRUE(oracle.optimal) << tag;
    ASSERT_EQ(r.status, LpStatus::kOptimal) << tag << " oracle l " << oracle.l;
    EXPECT_NEAR(r.l, oracle.l, 1e-9) << tag;
    worst = std::max(worst, std::abs(r.l - oracle.l));
    expect_primal_feasible(r, inst.W, tag);
    ++optimal_count[inst.family];
    if (r.l > 0.0) ++positive_count[inst.family];
  }
  // The mix must really contain both force-closure and non-force-closure grasps, infeasible
  // problems and every degenerate family.
  EXPECT_GT(positive_count["grasp"], 30);
  EXPECT_LT(positive_count["grasp"], optimal_count["grasp"] - 30);
  EXPECT_EQ(infeasible_count["infeasible"], 40);
  for (const char* family : {"duplicate columns", "one side", "coplanar", "collinear", "antipodal",
                             "rank deficient", "same point", "large (m = 64)"}) {
    EXPECT_GT(optimal_count[family], 0) << family;
  }
  EXPECT_EQ(positive_count["one side"], 0);
  char worst_text[32];
  std::snprintf(worst_text, sizeof worst_text, "%.3g", worst);
  RecordProperty("worst_abs_error_vs_glpk", worst_text);
}

// Theorem 1: for W of full rank, l* > 0 exactly when the origin is interior to conv(W),
// checked independently by qhull (epsilon > 0).
TEST(MinWeightLp, SignMatchesForceClosureFromQhull) {
  testing::LpInstanceGenerator gen(77);
  MinWeightLp solver;
  int closure = 0, open = 0;
  for (int k = 0; k < 300; ++k) {
    const auto inst = gen.grasp(gen.integer(3, 5), gen.uniform(0.0, 0.8), "grasp");
    const MinWeightResult& r = solver.solve(inst.W);
    ASSERT_EQ(r.status, LpStatus::kOptimal);
    if (std::abs(r.l) < 1e-7) continue;  // too close to the boundary to call either way
    const EpsilonResult eps = ferrari_canny_epsilon(inst.W);
    ASSERT_NE(eps.status, EpsilonStatus::kQhullFailure) << eps.qhull_message;
    EXPECT_EQ(r.l > 0.0, eps.epsilon > 0.0)
        << "instance " << k << " l " << r.l << " eps " << eps.epsilon;
    (r.l > 0.0 ? closure : open)++;
  }
  EXPECT_GT(closure, 30);
  EXPECT_GT(open, 30);
}

// The torque reference point (RefineOptions::torque_reference): wrenches built from p − c are
// T W with T = [I 0; −[c]× I] invertible, so {w : W w = 0} and l* do not change (GLPK agrees);
// ε, a ball in wrench space, does.
TEST(MinWeightLp, ValueDoesNotDependOnTheTorqueReferenceButEpsilonDoes) {
  std::mt19937 rng(2024);
  const FrictionPyramid pyramid(0.5, 4);
  MinWeightLp lp;
  WrenchMatrixData about_origin, about_c;
  int epsilon_changed = 0, closures = 0;
  for (int k = 0; k < 40; ++k) {
    const testing::SphereContacts contacts = testing::random_sphere_contacts(rng, 4, 0.04, Eigen::Vector3d(0.02, 0, 0));
    const Eigen::Vector3d c = 0.05 * testing::random_unit(rng);
    compute_wrench_matrix(pyramid, contacts.p, contacts.n, false, about_origin);
    const Eigen::Matrix3Xd p_RC = contacts.p.colwise() - c;
    compute_wrench_matrix(pyramid, p_RC, contacts.n, false, about_c);
    const MinWeightResult a = lp.solve(about_origin.W);
    const MinWeightResult b = lp.solve(about_c.W);
    ASSERT_EQ(a.status, LpStatus::kOptimal);
    ASSERT_EQ(b.status, LpStatus::kOptimal);
    EXPECT_NEAR(a.l, b.l, 1e-12) << "instance " << k;
    EXPECT_NEAR(b.l, frogger::testing::glpk_min_weight(about_c.W).l, 1e-9) << "instance " << k;
    if (a.l > 0.0) {
      ++closures;
      const double e_a = ferrari_canny_epsilon(about_origin.W).epsilon, e_b = ferrari_canny_epsilon(about_c.W).epsilon;
      epsilon_changed += std::abs(e_a - e_b) > 1e-6 * std::max(e_a, e_b) ? 1 : 0;
    }
  }
  EXPECT_GT(closures, 0);
  EXPECT_EQ(epsilon_changed, closures);
}

TEST(MinWeightLp, KnownValues) {
  MinWeightLp solver;
  // Columns +-e_r: uniform weights balance, l* = 1/m.
  Matrix6X W(6, 12);
  W << Eigen::Matrix<double, 6, 6>::Identity(), -Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_NEAR(solver.solve(W).l, 1.0 / 12.0, 1e-15);
  // All-zero W: every weight vector balances.
  EXPECT_NEAR(solver.solve(Matrix6X::Zero(6, 5)).l, 0.2, 1e-15);
  // Two columns e_1 and -2 e_1: w = (2/3, 1/3), l* = 1/3, the other rows are redundant.
  Matrix6X two = Matrix6X::Zero(6, 2);
  two(0, 0) = 1.0;
  two(0, 1) = -2.0;
  const MinWeightResult& r = solver.solve(two);
  ASSERT_EQ(r.status, LpStatus::kOptimal);
  EXPECT_NEAR(r.l, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(r.w[0], 2.0 / 3.0, 1e-15);
  // A single column away from the origin cannot balance.
  EXPECT_EQ(solver.solve(Matrix6X::Ones(6, 1)).status, LpStatus::kInfeasible);
  EXPECT_TRUE(std::isnan(solver.result().l));
}

TEST(MinWeightLp, WarmStartGivesTheColdAnswer) {
  std::mt19937 rng(5);
  const FrictionPyramid pyramid(0.7, 4);
  const auto map = testing::SphereContactMap::random(rng, 4, 22, 0.05);
  MinWeightLp cold, warm;
  Eigen::VectorXd q = Eigen::VectorXd::Random(22);
  Eigen::Matrix3Xd p, n;
  WrenchMatrixData data;
  int reused = 0;
  for (int step = 0; step < 300; ++step) {
    q += 0.01 * Eigen::VectorXd::Random(22);  // a slowly moving grasp, as in the refiner
    map.evaluate(q, p, n);
    compute_wrench_matrix(pyramid, p, n, false, data);
    const double l_cold = cold.solve(data.W).l;
    const MinWeightResult& r = warm.solve(data.W, true);
    ASSERT_EQ(r.status, LpStatus::kOptimal);
    EXPECT_NEAR(r.l, l_cold, 1e-12) << "step " << step;
    expect_primal_feasible(r, data.W, "warm step " + std::to_string(step));
    reused += r.used_warm_start;
  }
  EXPECT_GT(reused, 250);
  // A different column count invalidates the stored basis instead of misusing it.
  const MinWeightResult& other = warm.solve(Matrix6X::Random(6, 20), true);
  EXPECT_FALSE(other.used_warm_start);
}

// dl*/dq = sum (dl*/dW)(dW/dq) with dl*/dW = nu w*^T, through the sphere map (n = 22).
// Central differences (h = 1e-6) at 40 random grasps, both force closure and not. l* is
// piecewise smooth; random points are almost surely off the kinks.
TEST(MinWeightLp, GradientMatchesCentralDifferencesThroughQ) {
  std::mt19937 rng(11);
  const FrictionPyramid pyramid(0.7, 4);
  MinWeightLp solver;
  constexpr double h = 1e-6;
  int positive = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto map = testing::SphereContactMap::random(rng, 4, 22, 0.05);
    const Eigen::VectorXd q = Eigen::VectorXd::Random(22);
    Eigen::Matrix3Xd p, n;
    ContactKinematics kin;
    map.evaluate(q, p, n, &kin);
    WrenchMatrixData data;
    compute_wrench_matrix(pyramid, p, n, true, data);
    const MinWeightResult& r = solver.solve(data.W);
    ASSERT_EQ(r.status, LpStatus::kOptimal);
    positive += r.l > 0.0;
    ContactGradient gradient;
    Matrix6X scratch;
    chain_wrench_gradient(pyramid, data.grasp, r.dl_dW, &kin, scratch, gradient);
    const Eigen::VectorXd analytic = gradient.dh_dq;
    const auto l_at = [&](const Eigen::VectorXd& qq) {
      Eigen::Matrix3Xd pp, nn;
      map.evaluate(qq, pp, nn);
      WrenchMatrixData d;
      compute_wrench_matrix(pyramid, pp, nn, false, d);
      return solver.solve(d.W).l;
    };
    for (int b = 0; b < 22; ++b) {
      Eigen::VectorXd qp = q, qm = q;
      qp[b] += h;
      qm[b] -= h;
      const double fd = (l_at(qp) - l_at(qm)) / (2 * h);
      EXPECT_NEAR(analytic[b], fd, 1e-7) << "trial " << trial << " q" << b;
    }
  }
  EXPECT_GT(positive, 5);
  EXPECT_LT(positive, 35);
}

// dl*/dp_i and dl*/dn_i directly (each normal perturbed off the unit sphere by 1e-6, which the
// formulas accept; the validation tolerance is 1e-5).
TEST(MinWeightLp, GradientMatchesCentralDifferencesInContacts) {
  testing::LpInstanceGenerator gen(12);
  const FrictionPyramid pyramid(0.6, 5);
  MinWeightLp solver;
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    auto c = testing::random_sphere_contacts(gen.rng(), 4, 0.04, Eigen::Vector3d(0.01, 0.0, 0.02));
    WrenchMatrixData data;
    compute_wrench_matrix(pyramid, c.p, c.n, true, data);
    const MinWeightResult& r = solver.solve(data.W);
    ASSERT_EQ(r.status, LpStatus::kOptimal);
    ContactGradient gradient;
    Matrix6X scratch;
    chain_wrench_gradient(pyramid, data.grasp, r.dl_dW, nullptr, scratch, gradient);
    const Eigen::Matrix3Xd dl_dp = gradient.dh_dp, dl_dn = gradient.dh_dn;
    const auto l_at = [&](const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& n) {
      WrenchMatrixData d;
      compute_wrench_matrix(pyramid, p, n, false, d);
      return solver.solve(d.W).l;
    };
    for (int i = 0; i < 4; ++i) {
      for (int a = 0; a < 3; ++a) {
        Eigen::Matrix3Xd pp = c.p, pm = c.p, np = c.n, nm = c.n;
        pp(a, i) += h;
        pm(a, i) -= h;
        np(a, i) += h;
        nm(a, i) -= h;
        EXPECT_NEAR(dl_dp(a, i), (l_at(pp, c.n) - l_at(pm, c.n)) / (2 * h), 1e-6)
            << "trial " << trial << " p" << i << a;
        EXPECT_NEAR(dl_dn(a, i), (l_at(c.p, np) - l_at(c.p, nm)) / (2 * h), 1e-7)
            << "trial " << trial << " n" << i << a;
      }
    }
  }
}

TEST(MinWeightLp, MultiplierOfTheSumMatchesGlpksDual) {
  // The reported multiplier of 1^T w = 1 against GLPK's dual value of that row on the original
  // formulation (independent of how the solver fills `lambda`); both must equal l*, since l* is
  // positively homogeneous in the right-hand side s of 1^T w = s (dl*/ds = l*).
  testing::LpInstanceGenerator gen(13);
  MinWeightLp solver;
  for (int k = 0; k < 20; ++k) {
    const auto inst = gen.grasp(4, 0.2, "grasp");
    const MinWeightResult& r = solver.solve(inst.W);
    ASSERT_EQ(r.status, LpStatus::kOptimal);
    const testing::GlpkSolution glpk = testing::glpk_min_weight(inst.W);
    ASSERT_TRUE(glpk.optimal);
    EXPECT_NEAR(r.lambda, glpk.sum_dual, 1e-9 * std::max(1.0, std::abs(glpk.sum_dual))) << "instance " << k;
    EXPECT_NEAR(glpk.sum_dual, glpk.l, 1e-9) << "instance " << k;
  }
}

TEST(MinWeightLp, RejectsBadInputs) {
  MinWeightLp solver;
  Matrix6X W = Matrix6X::Random(6, 10);
  W(3, 4) = std::nan("");
  try {
    solver.solve(W);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'W'"));
  }
  EXPECT_THROW(solver.solve(Matrix6X(6, 0)), InputError);
  EXPECT_THROW(MinWeightLp(0), InputError);
  // More columns than the initial capacity is fine (the workspace grows once).
  MinWeightLp small(8);
  Matrix6X big(6, 16);
  big << Eigen::Matrix<double, 6, 8>::Random(), -Eigen::Matrix<double, 6, 8>::Random();
  EXPECT_EQ(small.solve(big).status, LpStatus::kOptimal);
}

}  // namespace
}  // namespace frogger
