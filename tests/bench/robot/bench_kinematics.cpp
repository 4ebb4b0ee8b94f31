// "FK of all links + Jacobians of all fingertip contact points" per built-in robot.
// Run: bench_kinematics --benchmark_repetitions=10 --benchmark_report_aggregates_only=true

#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

void fk_and_fingertip_jacobians(benchmark::State& state, const std::string& robot_name) {
  const RobotModelPtr model = load_builtin_robot(robot_name);
  KinematicsData data(*model);
  std::vector<Eigen::Matrix3Xd> jacobians(model->fingertips().size(),
                                          Eigen::Matrix3Xd(3, model->nq()));
  // A fixed set of configurations (seeded) so branch prediction sees realistic inputs.
  std::mt19937 rng(1);
  std::vector<Eigen::VectorXd> configurations;
  for (int i = 0; i < 64; ++i) {
    Eigen::VectorXd q = model->nominal_q();
    for (int k = model->num_base_coordinates(); k < model->nq(); ++k) {
      q[k] = std::uniform_real_distribution<double>(model->q_lower()[k], model->q_upper()[k])(rng);
    }
    configurations.push_back(q);
  }
  size_t next = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = configurations[next++ & 63u];
    forward_kinematics(*model, data, q);
    for (size_t i = 0; i < jacobians.size(); ++i) {
      const Fingertip& tip = model->fingertips()[i];
      point_jacobian(*model, data, tip.link, tip.p_LC, jacobians[i]);
    }
    benchmark::DoNotOptimize(jacobians.back().data());
    benchmark::ClobberMemory();
  }
  state.counters["nq"] = model->nq();
  state.counters["links"] = static_cast<double>(model->links().size());
}

void register_benchmarks() {
  for (const std::string& name : builtin_robot_names()) {
    benchmark::RegisterBenchmark(("FkAndFingertipJacobians/" + name).c_str(),
                                 [name](benchmark::State& state) {
                                   fk_and_fingertip_jacobians(state, name);
                                 });
  }
}

}  // namespace
}  // namespace frogger

int main(int argc, char** argv) {
  frogger::register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
