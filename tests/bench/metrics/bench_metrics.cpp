// Hot paths of the metrics module on an Allegro-sized problem: 4 contacts, ns = 4 (m = 16),
// n = 22 (floating hand), contacts on a sphere through a smooth synthetic map q -> (p, n).

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "metrics/contact_chain_rule.hpp"
#include "metrics/ferrari_canny.hpp"
#include "metrics/force_closure_residual.hpp"
#include "metrics/min_weight_lp.hpp"
#include "metrics/wrench_matrix.hpp"
#include "metrics_test_support.hpp"

namespace frogger {
namespace {

constexpr int kContacts = 4;
constexpr int kDofs = 22;
constexpr int kGrasps = 64;

// A fixed, seeded set of grasps cycled through by every benchmark; the "slow" set moves a
// little between consecutive grasps, like successive refiner iterates.
struct Fixture {
  FrictionPyramid pyramid{0.7, 4};
  std::vector<Eigen::Matrix3Xd> p, n;
  std::vector<ContactKinematics> kinematics;
  std::vector<Matrix6X> W;

  explicit Fixture(bool slowly_moving) {
    std::mt19937 rng(42);
    const auto map = testing::SphereContactMap::random(rng, kContacts, kDofs, 0.05);
    Eigen::VectorXd q = Eigen::VectorXd::Random(kDofs);
    WrenchMatrixData data;
    for (int k = 0; k < kGrasps; ++k) {
      q = slowly_moving ? Eigen::VectorXd(q + 0.005 * Eigen::VectorXd::Random(kDofs))
                        : Eigen::VectorXd(Eigen::VectorXd::Random(kDofs));
      Eigen::Matrix3Xd pk, nk;
      ContactKinematics kin;
      map.evaluate(q, pk, nk, &kin);
      compute_wrench_matrix(pyramid, pk, nk, false, data);
      p.push_back(pk);
      n.push_back(nk);
      kinematics.push_back(kin);
      W.push_back(data.W);
    }
  }
};

void BM_MinWeightLpWithGradient(benchmark::State& state) {
  const bool warm = state.range(0) != 0;
  const Fixture fixture(/*slowly_moving=*/true);
  MinWeightLp solver(16);
  size_t k = 0;
  long pivots = 0, solves = 0;
  for (auto _ : state) {
    const MinWeightResult& r = solver.solve(fixture.W[k], warm);
    benchmark::DoNotOptimize(r.dl_dW.data());
    pivots += r.iterations;
    ++solves;
    k = (k + 1) % fixture.W.size();
  }
  state.counters["pivots"] = static_cast<double>(pivots) / static_cast<double>(solves);
  state.SetLabel(warm ? "warm (slowly moving W)" : "cold");
}
BENCHMARK(BM_MinWeightLpWithGradient)->Arg(0)->Arg(1);

// W, the contact derivatives of G, the full dvec(W)/dq (96 x 22), LP, and dl*/dq by the chain rule.
void BM_WrenchMatrixAndJacobianQ(benchmark::State& state) {
  const Fixture fixture(false);
  WrenchMatrixData data;
  Eigen::MatrixXd dW_dq;
  size_t k = 0;
  for (auto _ : state) {
    compute_wrench_matrix(fixture.pyramid, fixture.p[k], fixture.n[k], true, data);
    wrench_matrix_jacobian_q(fixture.pyramid, data, fixture.kinematics[k], dW_dq);
    benchmark::DoNotOptimize(dW_dq.data());
    k = (k + 1) % fixture.p.size();
  }
}
BENCHMARK(BM_WrenchMatrixAndJacobianQ);

void BM_MinWeightMetricFullGradientQ(benchmark::State& state) {
  const Fixture fixture(true);
  WrenchMatrixData data;
  MinWeightLp solver(16);
  ContactGradient gradient;
  Matrix6X scratch;
  size_t k = 0;
  for (auto _ : state) {
    compute_wrench_matrix(fixture.pyramid, fixture.p[k], fixture.n[k], true, data);
    const MinWeightResult& r = solver.solve(data.W, true);
    chain_wrench_gradient(fixture.pyramid, data.grasp, r.dl_dW, &fixture.kinematics[k], scratch,
                          gradient);
    benchmark::DoNotOptimize(gradient.dh_dq.data());
    k = (k + 1) % fixture.p.size();
  }
}
BENCHMARK(BM_MinWeightMetricFullGradientQ);

void BM_FerrariCannyQhull(benchmark::State& state) {
  const Fixture fixture(false);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ferrari_canny_epsilon(fixture.W[k]).epsilon);
    k = (k + 1) % fixture.W.size();
  }
}
BENCHMARK(BM_FerrariCannyQhull);

void BM_ForceClosureResidualWithGradient(benchmark::State& state) {
  const Fixture fixture(false);
  ForceClosureResidual residual(fixture.pyramid, kContacts);
  GraspMapData grasp;
  ContactGradient gradient;
  size_t k = 0;
  for (auto _ : state) {
    compute_grasp_map(fixture.p[k], fixture.n[k], true, grasp);
    const ForceClosureResidualResult& r = residual.evaluate(grasp);
    chain_grasp_map_gradient(grasp, r.dh_dG, &fixture.kinematics[k], gradient);
    benchmark::DoNotOptimize(gradient.dh_dq.data());
    k = (k + 1) % fixture.p.size();
  }
}
BENCHMARK(BM_ForceClosureResidualWithGradient);

}  // namespace
}  // namespace frogger

BENCHMARK_MAIN();
