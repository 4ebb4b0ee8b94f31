// Steady-state solves must not touch the heap: this binary replaces the global operator new with
// a counting one (which is why it is a binary of its own).

// GCC inlines the replaced operators into library code and then reports malloc/free pairs as
// mismatched new/delete; they are matched by construction here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "metrics/contact_chain_rule.hpp"
#include "metrics/min_weight_lp.hpp"
#include "metrics/wrench_matrix.hpp"
#include "metrics_test_support.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t alignment) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(alignment);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace frogger {
namespace {

TEST(MinWeightLpAllocation, SteadyStateSolvesDoNotAllocate) {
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
  const long before = g_allocations.load();
  int optimal = 0;
  for (size_t k = 0; k < 50; ++k) {
    optimal += pipeline(k, false) == LpStatus::kOptimal;
    optimal += pipeline(k, true) == LpStatus::kOptimal;
  }
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(optimal, 100);
}

}  // namespace
}  // namespace frogger
