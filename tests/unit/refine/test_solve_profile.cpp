// What a solve reports about itself (RefineResult's counts and SolveTimings, TrialResult's
// per-solve records): counts consistent with each other and with the trial's records, times
// non-negative and a split of the solve's wall time. No timing
// thresholds: speed lives in the benchmarks.

#include <gtest/gtest.h>

#include <limits>

#include "refine/refiner.hpp"
#include "refine/trial_loop.hpp"
#include "refine_test_support.hpp"

namespace frogger {
namespace {

RefineOptions profile_options() {
  RefineOptions options;
  options.seed = 5;
  options.max_solves_per_trial = 3;
  options.max_evaluations = 300;
  options.trial_time_limit_s = std::numeric_limits<double>::infinity();
  return options;
}

void expect_consistent(const RefineResult& r) {
  EXPECT_GE(r.iterations, 1);  // SLSQP asks for the gradient at the start
  EXPECT_LE(r.iterations, r.evaluations);
  EXPECT_LE(r.point_evaluations, r.evaluations);
  // NLopt evaluates each constraint block once per finite objective value: one or two blocks.
  EXPECT_GE(r.constraint_evaluations, r.evaluations - 1);
  EXPECT_LE(r.constraint_evaluations, 2 * r.evaluations);
  const SolveTimings& t = r.timings;
  for (const double part : {t.setup_s, t.kinematics_s, t.sdf_s, t.metric_s, t.collision_s, t.callbacks_s, t.nlopt_s}) {
    EXPECT_GE(part, 0.0);
  }
  EXPECT_GT(t.kinematics_s, 0.0);
  EXPECT_GT(t.sdf_s, 0.0);
  EXPECT_LE(t.kinematics_s + t.sdf_s + t.metric_s + t.collision_s, t.callbacks_s);
  // Measured separately (the callback laps vs the solve's start and end): nested intervals of
  // one steady clock, equal up to the rounding of the summed laps.
  EXPECT_LE(t.callbacks_s, r.solve_time_s * (1.0 + 1e-9) + 1e-12);
  EXPECT_NEAR(t.callbacks_s + t.nlopt_s, r.solve_time_s, 1e-9);
  EXPECT_GE(r.validation_time_s, 0.0);
}

TEST(SolveProfile, CountsAndSplitAreConsistent) {
  for (const char* robot : {"allegro_rh", "barrett_bh280"}) {
    SCOPED_TRACE(robot);
    const RefineScenePtr scene = test::make_scene(robot, "analytic_box", profile_options());
    const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
    SamplerWorkspace sampler_workspace(scene->robot());
    std::mt19937_64 rng(11);
    RefineWorkspace workspace(scene);
    for (int k = 0; k < 2; ++k) {
      const InitialGuess guess = sampler.sample(rng, sampler_workspace);
      expect_consistent(refine(workspace, guess.q, guess.base.q_WB.toRotationMatrix()));
    }
  }
}

TEST(SolveProfile, TrialRecordsEverySolve) {
  const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_cylinder", profile_options());
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  const std::vector<TrialResult> trials = generate_trials(scene, sampler, 3, 1);
  for (const TrialResult& trial : trials) {
    ASSERT_EQ(trial.solves.size(), static_cast<std::size_t>(trial.num_solves));
    ASSERT_EQ(trial.sample_times_s.size(), trial.solves.size());
    double sum = 0.0;
    for (std::size_t j = 0; j < trial.solves.size(); ++j) {
      const SolveRecord& s = trial.solves[j];
      EXPECT_EQ(s.sample_time_s, trial.sample_times_s[j]);
      EXPECT_EQ(s.solve_time_s + s.validation_time_s, trial.solve_times_s[j]);
      EXPECT_LE(s.iterations, s.evaluations);
      EXPECT_GE(s.timings.nlopt_s, 0.0);
      // Every solve but a trial's last was infeasible and says which group failed first.
      if (j + 1 < trial.solves.size()) {
        EXPECT_FALSE(s.feasible);
        EXPECT_FALSE(s.first_violated.empty());
      }
      EXPECT_EQ(s.feasible, s.first_violated.empty());
      sum += s.sample_time_s + s.timings.setup_s + s.solve_time_s + s.validation_time_s;
    }
    EXPECT_LE(sum, trial.total_time_s);
    const SolveRecord& last = trial.solves.back();
    EXPECT_EQ(last.iterations, trial.result.iterations);
    EXPECT_EQ(last.evaluations, trial.result.evaluations);
    EXPECT_EQ(last.constraint_evaluations, trial.result.constraint_evaluations);
    EXPECT_EQ(last.feasible, trial.result.feasible());
    EXPECT_EQ(last.first_violated, trial.result.evaluation.first_violated);
    EXPECT_EQ(last.normalized_min_weight, trial.result.evaluation.normalized_min_weight);
  }
}

// Profiling does not change what a solve returns: two fresh workspaces, same answer bit for bit
// (the timers only read the clock), and the counts agree too.
TEST(SolveProfile, CountsAreReproducible) {
  const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_box", profile_options());
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(scene->robot());
  std::mt19937_64 rng(8);
  const InitialGuess guess = sampler.sample(rng, sampler_workspace);
  RefineWorkspace a(scene), b(scene);
  const RefineResult ra = refine(a, guess.q, guess.base.q_WB.toRotationMatrix());
  const RefineResult rb = refine(b, guess.q, guess.base.q_WB.toRotationMatrix());
  EXPECT_EQ(ra.q, rb.q);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(ra.evaluations, rb.evaluations);
  EXPECT_EQ(ra.constraint_evaluations, rb.constraint_evaluations);
}

// ftol_rel only adds a termination test to the same SLSQP path: a solve with it stops no later
// than the one without, from the same start, and stays reproducible.
TEST(SolveProfile, FtolStopsNoLater) {
  RefineOptions options = profile_options();
  const RefineScenePtr plain = test::make_scene("allegro_rh", "analytic_sphere", options);
  options.ftol_rel = 1e-3;
  const RefineScenePtr stopping = test::make_scene("allegro_rh", "analytic_sphere", options);
  const HeuristicSampler sampler = make_sampler(*plain, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(plain->robot());
  std::mt19937_64 rng(21);
  RefineWorkspace a(plain), b(stopping);
  for (int k = 0; k < 3; ++k) {
    const InitialGuess guess = sampler.sample(rng, sampler_workspace);
    const Eigen::Matrix3d R = guess.base.q_WB.toRotationMatrix();
    const RefineResult full = refine(a, guess.q, R);
    const RefineResult early = refine(b, guess.q, R);
    EXPECT_LE(early.evaluations, full.evaluations) << "guess " << k;
    EXPECT_LE(early.iterations, full.iterations) << "guess " << k;
    expect_consistent(early);
    const RefineResult again = refine(b, guess.q, R);
    EXPECT_EQ(again.q, early.q);
  }
}

}  // namespace
}  // namespace frogger
