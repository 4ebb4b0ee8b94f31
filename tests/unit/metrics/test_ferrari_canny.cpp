// Ferrari-Canny epsilon: closed-form polytopes, a brute-force facet enumeration on random
// grasps, and the -1 cases (origin outside, flat hull).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "common/error.hpp"
#include "lp_instances.hpp"
#include "metrics/ferrari_canny.hpp"
#include "metrics/min_weight_lp.hpp"
#include "metrics/wrench_matrix.hpp"

namespace frogger {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

Matrix6X cross_polytope(double shift) {
  Matrix6X W(6, 12);
  W << Matrix6::Identity(), -Matrix6::Identity();
  W.row(0).array() += shift;
  return W;
}

TEST(FerrariCanny, CrossPolytope) {
  // conv{+-e_r} = {x : sum |x_r| <= 1}: facet distance 1/sqrt(6).
  EXPECT_NEAR(ferrari_canny_epsilon(cross_polytope(0.0)).epsilon, 1.0 / std::sqrt(6.0), 1e-14);
  // Shifted by t along e_1, the nearest facets are s.x = 1 - |t| with s_1 = -sign(t).
  for (const double t : {0.1, -0.3, 0.7}) {
    const EpsilonResult r = ferrari_canny_epsilon(cross_polytope(t));
    EXPECT_EQ(r.status, EpsilonStatus::kForceClosure);
    EXPECT_NEAR(r.epsilon, (1.0 - std::abs(t)) / std::sqrt(6.0), 1e-14) << t;
  }
  // Shifted out of the origin, or onto the boundary: not force closure.
  EXPECT_EQ(ferrari_canny_epsilon(cross_polytope(1.5)).status, EpsilonStatus::kNotForceClosure);
  EXPECT_EQ(ferrari_canny_epsilon(cross_polytope(1.5)).epsilon, -1.0);
  EXPECT_EQ(ferrari_canny_epsilon(cross_polytope(1.0)).epsilon, -1.0);
}

TEST(FerrariCanny, HypercubeAndRegularSimplex) {
  Matrix6X cube(6, 64);
  for (int k = 0; k < 64; ++k) {
    for (int r = 0; r < 6; ++r) cube(r, k) = (k >> r) & 1 ? 0.5 : -0.5;
  }
  EXPECT_NEAR(ferrari_canny_epsilon(cube).epsilon, 0.5, 1e-14);
  // Regular 6-simplex inscribed in the sphere of radius R: inradius R/6. Vertices: the standard
  // basis of R^7 centred and expressed in an orthonormal basis of the hyperplane sum x = 0.
  Eigen::Matrix<double, 7, 7> E = Eigen::Matrix<double, 7, 7>::Identity();
  E.rowwise() -= E.colwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix<double, 7, 7>> svd(E, Eigen::ComputeFullU);
  const Matrix6X simplex = svd.matrixU().leftCols(6).transpose() * E;  // 6 x 7
  const double circumradius = simplex.col(0).norm();
  EXPECT_NEAR(ferrari_canny_epsilon(2.0 * simplex / circumradius).epsilon, 2.0 / 6.0, 1e-13);
}

TEST(FerrariCanny, FlatOrTooSmallHullsAreNotForceClosure) {
  // Antipodal two-finger grasp: no torque about the grasp axis is possible, the hull is 5-D.
  testing::LpInstanceGenerator gen(3);
  for (int k = 0; k < 10; ++k) {
    const EpsilonResult r = ferrari_canny_epsilon(gen.antipodal().W);
    EXPECT_EQ(r.status, EpsilonStatus::kNotFullDimensional);
    EXPECT_EQ(r.epsilon, -1.0);
  }
  EXPECT_EQ(ferrari_canny_epsilon(Matrix6X::Random(6, 6)).status,
            EpsilonStatus::kNotFullDimensional);
  EXPECT_EQ(ferrari_canny_epsilon(gen.rank_deficient().W).status,
            EpsilonStatus::kNotFullDimensional);
  EXPECT_EQ(ferrari_canny_epsilon(Matrix6X::Zero(6, 10)).status,
            EpsilonStatus::kNotFullDimensional);
}

TEST(FerrariCanny, OneSidedGraspsAreNotForceClosure) {
  testing::LpInstanceGenerator gen(4);
  for (int k = 0; k < 20; ++k) {
    const auto inst = gen.one_side();
    if (inst.W.cols() < 7) continue;
    EXPECT_EQ(ferrari_canny_epsilon(inst.W).epsilon, -1.0);
  }
}

// Oracle: every 6-subset of columns spanning a hyperplane a.x = 1 is a facet plane when all
// columns satisfy a.x <= 1 (origin inside) and a separating plane when all satisfy a.x >= 1
// (origin outside). epsilon = min 1/||a|| over the former, -1 if any of the latter exists.
double brute_force_epsilon(const Matrix6X& W) {
  const int m = static_cast<int>(W.cols());
  const double tol = 1e-9;
  double best = INFINITY;
  std::vector<int> idx(6);
  for (int k = 0; k < 6; ++k) idx[static_cast<size_t>(k)] = k;
  while (true) {
    Matrix6 X;
    for (int k = 0; k < 6; ++k) X.col(k) = W.col(idx[static_cast<size_t>(k)]);
    const Eigen::FullPivLU<Matrix6> lu(X.transpose());
    if (lu.isInvertible()) {
      const Eigen::Matrix<double, 6, 1> a = lu.solve(Eigen::Matrix<double, 6, 1>::Ones());
      const Eigen::RowVectorXd values = a.transpose() * W;
      if (values.maxCoeff() <= 1.0 + tol) best = std::min(best, 1.0 / a.norm());
      if (values.minCoeff() >= 1.0 - tol) return -1.0;
    }
    int pos = 5;
    while (pos >= 0 && idx[static_cast<size_t>(pos)] == m - 6 + pos) --pos;
    if (pos < 0) break;
    ++idx[static_cast<size_t>(pos)];
    for (int k = pos + 1; k < 6; ++k)
      idx[static_cast<size_t>(k)] = idx[static_cast<size_t>(k - 1)] + 1;
  }
  return std::isfinite(best) ? best : -1.0;
}

TEST(FerrariCanny, MatchesBruteForceOnRandomGrasps) {
  testing::LpInstanceGenerator gen(5);
  MinWeightLp lp;
  int closure = 0;
  for (int k = 0; k < 60; ++k) {
    // 3-4 contacts with 3-4 sided pyramids keep m <= 16 (at most 8008 subsets).
    testing::LpInstance inst = gen.grasp(gen.integer(3, 4), gen.uniform(0.0, 0.5), "grasp");
    if (inst.W.cols() > 16) inst.W = inst.W.leftCols(16).eval();
    if (inst.W.cols() < 7) continue;
    const double l = lp.solve(inst.W).l;
    if (std::abs(l) < 1e-6) continue;  // near the boundary the oracle's tolerance decides
    const EpsilonResult r = ferrari_canny_epsilon(inst.W);
    ASSERT_NE(r.status, EpsilonStatus::kQhullFailure) << r.qhull_message;
    const double expected = brute_force_epsilon(inst.W);
    if (expected < 0.0) {
      EXPECT_EQ(r.epsilon, -1.0) << k;
    } else {
      EXPECT_NEAR(r.epsilon, expected, 1e-10 * (1.0 + expected)) << k;
      ++closure;
    }
  }
  EXPECT_GT(closure, 5);
}

// Symmetric grasp: four contacts at a regular tetrahedron's vertices on a sphere (mu = 1,
// ns = 4, m = 16). Checked against the brute force, and against scaling: contacts on a sphere of
// radius r give torques proportional to r, and at r -> 0 the hull flattens (no torque).
TEST(FerrariCanny, RegularTetrahedralGraspOnASphere) {
  const FrictionPyramid pyramid(1.0, 4);
  Eigen::Matrix3Xd u(3, 4);
  u << 1, 1, -1, -1, 1, -1, 1, -1, 1, -1, -1, 1;
  u /= std::sqrt(3.0);
  WrenchMatrixData data;
  compute_wrench_matrix(pyramid, 0.05 * u, -u, false, data);
  const EpsilonResult r = ferrari_canny_epsilon(data.W);
  ASSERT_EQ(r.status, EpsilonStatus::kForceClosure);
  EXPECT_NEAR(r.epsilon, brute_force_epsilon(data.W), 1e-12);
  // The ball must fit inside the torque range: epsilon <= max torque = r * |f_t| <= 0.05 mu/sqrt2.
  EXPECT_LT(r.epsilon, 0.05 / std::sqrt(2.0));
  compute_wrench_matrix(pyramid, 1e-12 * u, -u, false, data);
  EXPECT_EQ(ferrari_canny_epsilon(data.W).epsilon, -1.0);
}

TEST(FerrariCanny, RejectsBadInputs) {
  Matrix6X W = Matrix6X::Random(6, 10);
  W(0, 0) = INFINITY;
  try {
    ferrari_canny_epsilon(W);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'W'"));
  }
  EXPECT_THROW(ferrari_canny_epsilon(Matrix6X(6, 0)), InputError);
}

}  // namespace
}  // namespace frogger
