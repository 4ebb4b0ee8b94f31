// Steady-state solves must not touch the heap: this binary links the counting operator new
// (tests/support/counting_allocator.cpp), which is why it is a binary of its own.

#include <gtest/gtest.h>

#include "documented_skip.hpp"

#include <random>

#include "counting_allocator.hpp"
#include "metrics/contact_chain_rule.hpp"
#include "metrics/min_weight_lp.hpp"
#include "metrics/wrench_matrix.hpp"
#include "metrics_test_support.hpp"

namespace frogger {
namespace {

TEST(MinWeightLpAllocation, SteadyStateSolvesDoNotAllocate) {
  if (!test::counting_allocations()) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " allocation counting is off under AddressSanitizer";
  std::mt19937 rng(1);
  const FrictionPyramid pyramid(0.7, 4);
  const auto map = testing::SphereContactMap::random(rng, 4, 22, 0.05);
  std::vector<Eigen::VectorXd> configurations;
  for (int k = 0; k < 50; ++k) configurations.push_back(Eigen::VectorXd::Random(22));
  std::vector<Eigen::Matrix3Xd> p(50), n(50);
  std::vector<ContactKinematics> kin(50);
  for (int k = 0; k < 50; ++k)
    map.evaluate(configurations[static_cast<size_t>(k)], p[static_cast<size_t>(k)],
                 n[static_cast<size_t>(k)], &kin[static_cast<size_t>(k)]);

  MinWeightLp solver(16);
  WrenchMatrixData data;
  ContactGradient gradient;
  Matrix6X scratch;
  const auto pipeline = [&](size_t k, bool warm) {
    compute_wrench_matrix(pyramid, p[k], n[k], true, data);
    const MinWeightResult& r = solver.solve(data.W, warm);
    chain_wrench_gradient(pyramid, data.grasp, r.dl_dW, &kin[k], scratch, gradient);
    return r.status;
  };
  pipeline(0, false);  // sizes every buffer once
  const long before = test::allocation_count();
  int optimal = 0;
  for (size_t k = 0; k < 50; ++k) {
    optimal += pipeline(k, false) == LpStatus::kOptimal;
    optimal += pipeline(k, true) == LpStatus::kOptimal;
  }
  const long allocations = test::allocation_count() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(optimal, 100);
}

}  // namespace
}  // namespace frogger
