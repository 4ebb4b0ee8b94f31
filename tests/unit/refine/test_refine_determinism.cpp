// Same seed ⇒ bitwise identical q* whatever the thread count, and whatever a workspace solved
// before (no state leaks between candidates).

#include <cstring>

#include <gtest/gtest.h>

#include "refine/refiner.hpp"
#include "refine_test_support.hpp"

namespace frogger {
namespace {

bool bitwise_equal(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<size_t>(a.size()) * sizeof(double)) == 0;
}

RefineOptions deterministic_options() {
  RefineOptions options;
  options.seed = 99;
  options.max_solves_per_trial = 2;  // no wall-clock limit may bind
  options.max_evaluations = 200;     // keeps the test fast; the property does not depend on it
  options.trial_time_limit_s = std::numeric_limits<double>::infinity();
  return options;
}

TEST(RefineDeterminism, SameSeedSameResultWithOneAndTwoThreads) {
  const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_box", deterministic_options());
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  const std::vector<TrialResult> serial = generate_trials(scene, sampler, 4, 1);
  const std::vector<TrialResult> parallel = generate_trials(scene, sampler, 4, 2);
  ASSERT_EQ(serial.size(), 4u);
  ASSERT_EQ(parallel.size(), 4u);
  for (size_t i = 0; i < serial.size(); ++i) {
    EXPECT_EQ(serial[i].seed, parallel[i].seed);
    EXPECT_EQ(serial[i].num_solves, parallel[i].num_solves) << "trial " << i;
    EXPECT_TRUE(bitwise_equal(serial[i].result.q, parallel[i].result.q)) << "trial " << i;
    EXPECT_TRUE(serial[i].result.R_ref == parallel[i].result.R_ref) << "trial " << i;
    EXPECT_EQ(serial[i].feasible, parallel[i].feasible) << "trial " << i;
  }
}

TEST(RefineDeterminism, WorkspaceHistoryDoesNotMatter) {
  const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_sphere", deterministic_options());
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(scene->robot());
  std::mt19937_64 rng(3);
  const InitialGuess first = sampler.sample(rng, sampler_workspace);
  const InitialGuess second = sampler.sample(rng, sampler_workspace);
  const Eigen::Matrix3d R_first = first.base.q_WB.toRotationMatrix();
  const Eigen::Matrix3d R_second = second.base.q_WB.toRotationMatrix();

  RefineWorkspace fresh(scene);
  const RefineResult alone = refine(fresh, second.q, R_second);
  RefineWorkspace used(scene);
  refine(used, first.q, R_first);
  const RefineResult after = refine(used, second.q, R_second);
  EXPECT_TRUE(bitwise_equal(alone.q, after.q));
  EXPECT_EQ(alone.evaluations, after.evaluations);
}

TEST(RefineDeterminism, PaperHessianIsReproducibleOnMeshes) {
  RefineOptions options = deterministic_options();
  options.hessian_method = HessianMethod::kPaper;
  options.max_evaluations = 60;
  const RefineScenePtr scene = test::make_scene("allegro_rh", "sphere", options);  // mesh sphere
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(scene->robot());
  std::mt19937_64 rng(4);
  const InitialGuess guess = sampler.sample(rng, sampler_workspace);
  RefineWorkspace workspace(scene);
  RefineControls controls;
  controls.seed = 17;
  const RefineResult a = refine(workspace, guess.q, guess.base.q_WB.toRotationMatrix(), controls);
  const RefineResult b = refine(workspace, guess.q, guess.base.q_WB.toRotationMatrix(), controls);
  EXPECT_TRUE(bitwise_equal(a.q, b.q));
}

}  // namespace
}  // namespace frogger
