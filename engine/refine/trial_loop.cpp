#include "refine/trial_loop.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <exception>
#include <mutex>
#include <random>
#include <thread>

#include "common/error.hpp"

namespace frogger {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t candidate_seed(std::uint64_t request_seed, std::uint64_t index) {
  return splitmix64(splitmix64(request_seed) ^ splitmix64(index + 0x632BE59BD9B4E019ull));
}

HeuristicSampler make_sampler(const RefineScene& scene, SamplerOptions base) {
  if (scene.options().table) base.table_height = 0.0;
  return HeuristicSampler(scene.robot_ptr(), scene.object_ptr(), scene.X_WO(), base);
}

TrialResult run_trial(RefineWorkspace& workspace, const HeuristicSampler& sampler,
                      SamplerWorkspace& sampler_workspace, std::uint64_t trial_seed,
                      const std::atomic<bool>* cancel) {
  const RefineOptions& options = workspace.scene().options();
  require(&sampler.robot() == &workspace.scene().robot(),
          "run_trial: the sampler was built for robot '" + sampler.robot().name() +
              "', the scene holds another robot model");
  TrialResult trial;
  trial.seed = trial_seed;
  std::mt19937_64 rng(trial_seed);
  const Clock::time_point start = Clock::now();
  for (int solve = 0;; ++solve) {
    const double elapsed = seconds_since(start);
    const bool out_of_time = elapsed >= options.trial_time_limit_s;
    const bool out_of_solves = options.max_solves_per_trial > 0 && solve >= options.max_solves_per_trial;
    const bool cancelled = cancel != nullptr && cancel->load(std::memory_order_relaxed);
    if (solve > 0 && (out_of_time || out_of_solves || cancelled)) break;

    const Clock::time_point sample_start = Clock::now();
    const InitialGuess guess = sampler.sample(rng, sampler_workspace);
    trial.sample_times_s.push_back(seconds_since(sample_start));

    RefineControls controls;
    controls.seed = candidate_seed(trial_seed, static_cast<std::uint64_t>(solve));
    controls.time_limit_s = std::max(0.0, options.trial_time_limit_s - seconds_since(start));
    controls.cancel = cancel;
    const Eigen::Matrix3d R_ref = guess.base.q_WB.normalized().toRotationMatrix();
    trial.result = refine(workspace, guess.q, R_ref, controls);
    trial.solve_times_s.push_back(trial.result.solve_time_s + trial.result.validation_time_s);
    SolveRecord record;
    record.iterations = trial.result.iterations;
    record.evaluations = trial.result.evaluations;
    record.constraint_evaluations = trial.result.constraint_evaluations;
    record.feasible = trial.result.feasible();
    record.first_violated = trial.result.evaluation.first_violated;
    record.normalized_min_weight = trial.result.evaluation.normalized_min_weight;
    record.sample_time_s = trial.sample_times_s.back();
    record.solve_time_s = trial.result.solve_time_s;
    record.validation_time_s = trial.result.validation_time_s;
    record.timings = trial.result.timings;
    trial.solves.push_back(record);
    ++trial.num_solves;
    if (trial.result.feasible()) {
      trial.feasible = true;
      break;
    }
  }
  trial.total_time_s = seconds_since(start);
  return trial;
}

std::vector<TrialResult> generate_trials(const RefineScenePtr& scene, const HeuristicSampler& sampler,
                                         int num_trials, int num_threads) {
  require(scene != nullptr, "generate_trials: scene is null");
  require(num_trials >= 0, "generate_trials: num_trials must be >= 0, got " + std::to_string(num_trials));
  require(num_threads >= 1, "generate_trials: num_threads must be >= 1, got " + std::to_string(num_threads));
  std::vector<TrialResult> results(static_cast<size_t>(num_trials));
  std::atomic<int> next_trial{0};
  std::mutex error_mutex;
  std::exception_ptr first_error;

  // Each worker owns its workspaces and pulls trial indices; a trial's result depends only on
  // its index, so the assignment of trials to threads does not matter.
  auto worker = [&]() {
    try {
      RefineWorkspace workspace(scene);
      SamplerWorkspace sampler_workspace(scene->robot());
      for (int i = next_trial.fetch_add(1); i < num_trials; i = next_trial.fetch_add(1)) {
        results[static_cast<size_t>(i)] =
            run_trial(workspace, sampler, sampler_workspace,
                      candidate_seed(scene->options().seed, static_cast<std::uint64_t>(i)));
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!first_error) first_error = std::current_exception();
      next_trial.store(num_trials);  // stop the others early
    }
  };
  const int thread_count = std::min(num_threads, std::max(num_trials, 1));
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(thread_count - 1));
  for (int t = 1; t < thread_count; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
  if (first_error) std::rethrow_exception(first_error);
  return results;
}

}  // namespace frogger
