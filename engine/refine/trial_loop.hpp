#pragma once
// The paper's trial loop (method.md §6, last paragraph): sample an initial guess with the
// heuristic sampler (§8), refine it, and resample until a grasp is feasible or the trial's
// time (RefineOptions::trial_time_limit_s) or solve budget (max_solves_per_trial) runs out.
// generate_trials() runs many trials on a thread pool; results depend on (options.seed, trial
// index) only, never on the thread count, as long as no wall-clock limit binds.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "refine/refine_result.hpp"
#include "refine/refiner.hpp"
#include "sampler/heuristic_sampler.hpp"

namespace frogger {

/// What one solve of a trial did (its counts and time split; see RefineResult).
struct SolveRecord {
  int iterations = 0;
  int evaluations = 0;
  int constraint_evaluations = 0;
  bool feasible = false;
  /// The check at its q*: the first constraint group out of tolerance (empty when feasible) ...
  std::string first_violated;
  /// ... and m·l* there (kFailedNormalizedMinWeight when the LP had no solution).
  double normalized_min_weight = 0.0;
  double sample_time_s = 0.0;      ///< drawing its initial guess
  double solve_time_s = 0.0;       ///< SLSQP wall time
  double validation_time_s = 0.0;  ///< independent check
  SolveTimings timings;
};

/// What one trial produced.
struct TrialResult {
  std::uint64_t seed = 0;   ///< the trial's seed (see candidate_seed)
  bool feasible = false;    ///< a feasible grasp was found
  /// The first feasible solve, or the last solve when none was feasible.
  RefineResult result;
  int num_solves = 0;                  ///< initial guesses refined
  double total_time_s = 0.0;           ///< wall-clock time of the whole trial (s)
  std::vector<double> solve_times_s;   ///< per solve: SLSQP + validation (s)
  std::vector<double> sample_times_s;  ///< per solve: drawing the initial guess (s)
  std::vector<SolveRecord> solves;     ///< per solve: counts and time split
};

/// Seed of candidate / trial `index` of a request seeded with `request_seed` (SplitMix64 of
/// both): independent streams, and the same value however the work is batched.
std::uint64_t candidate_seed(std::uint64_t request_seed, std::uint64_t index);

/// A sampler matching the scene: same robot, object and X_WO; with RefineOptions::table the
/// table plane at z = 0. `base` supplies the other sampler options.
HeuristicSampler make_sampler(const RefineScene& scene, SamplerOptions base = {});

/// One trial with its own generator std::mt19937_64(trial_seed) for the guesses; solve j uses
/// RefineControls::seed = candidate_seed(trial_seed, j). The sampler must be for the scene's
/// robot. `cancel` (optional) ends the trial at the next evaluation.
TrialResult run_trial(RefineWorkspace& workspace, const HeuristicSampler& sampler,
                      SamplerWorkspace& sampler_workspace, std::uint64_t trial_seed,
                      const std::atomic<bool>* cancel = nullptr);

/// Trials 0..num_trials−1 (trial i seeded candidate_seed(options.seed, i)) on `num_threads`
/// std::threads (≥ 1), each with its own workspaces; results in trial order.
std::vector<TrialResult> generate_trials(const RefineScenePtr& scene, const HeuristicSampler& sampler,
                                         int num_trials, int num_threads = 1);

}  // namespace frogger
