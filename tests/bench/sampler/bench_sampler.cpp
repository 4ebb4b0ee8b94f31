// Time per initial guess of the heuristic sampler (palm placement + fingertip IK) with its
// default options, on the analytic box: the floating Allegro hand, and the arm on the table.
// The target (moved here from the unit tests): median below 0.15 s per sample, the default IK
// time cap being 0.1 s.
// Run: bench_sampler --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "object/builtin_objects.hpp"
#include "robot/builtin_robots.hpp"
#include "sampler/heuristic_sampler.hpp"

namespace frogger {
namespace {

void sample(benchmark::State& state, const std::string& robot_name, bool table) {
  const RobotModelPtr robot = load_builtin_robot(robot_name);
  const auto object = load_builtin_object("analytic_box");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  SamplerOptions options;
  if (table) {  // the object rests on z = 0, 0.7 m in front of the arm base
    X_WO.translation() = Eigen::Vector3d(0.7, 0.0, -object->bounding_box().lower.z());
    options.table_height = 0.0;
  }
  const HeuristicSampler sampler(robot, object, X_WO, options);
  SamplerWorkspace workspace(*robot);
  std::mt19937_64 rng(2023);
  for (auto _ : state) {
    const InitialGuess guess = sampler.sample(rng, workspace);
    benchmark::DoNotOptimize(guess.q.data());
  }
}

BENCHMARK_CAPTURE(sample, allegro_rh_floating, std::string("allegro_rh"), false)
    ->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(sample, fr3_allegro_rh_table, std::string("fr3_allegro_rh"), true)
    ->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace frogger

BENCHMARK_MAIN();
