// Load benchmark of the grasp server (issue 5): the C++ client against frogger-server on
// loopback, allegro_rh on a built-in object, the same heuristic candidates everywhere.
//   1. in-process, one thread: refine() of the N candidates on one RefineWorkspace (reference);
//   2. server with 1 worker thread, one batch of N: the per-candidate gRPC overhead is
//      wall(server) / wall(in-process) − 1 (target ≤ 5 % at N = 256);
//   3. server with 2 worker threads: batches of 1, 16 and N — throughput (candidates/s), p50/p99
//      of the call latency and of the server-side time per candidate (solve + check); the
//      batch-N throughput over the in-process one (target ≥ 1.8×).
//
//   bench_server_load [--object box] [--n 256] [--max-evaluations 1000] [--singles 32]
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "engine_candidate_solver.hpp"
#include "engine_result_conversion.hpp"
#include "frogger/client/client.hpp"
#include "object/builtin_objects.hpp"
#include "proto_conversions.hpp"
#include "refine/trial_loop.hpp"
#include "robot/builtin_robots.hpp"
#include "server_process.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace v1 = frogger::v1;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double at = p * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

struct Run {
  double wall_s = 0.0;
  std::vector<double> call_latencies_s;
  std::vector<double> candidate_times_s;
  int feasible = 0;
};

// Refines `candidates` as batches of `batch` candidates, one call after the other.
Run run_batches(frogger::Client& client, const v1::RefineRequest& base,
                const std::vector<v1::Candidate>& candidates, std::size_t batch) {
  Run run;
  const auto start = Clock::now();
  for (std::size_t first = 0; first < candidates.size(); first += batch) {
    v1::RefineRequest request = base;
    for (std::size_t i = first; i < std::min(first + batch, candidates.size()); ++i) {
      *request.add_candidates() = candidates[i];
    }
    const auto call_start = Clock::now();
    const std::vector<v1::GraspResult> results = client.refine(request);
    run.call_latencies_s.push_back(seconds_since(call_start));
    for (const v1::GraspResult& result : results) {
      run.candidate_times_s.push_back(result.solve_time() + result.validation_time());
      run.feasible += result.feasible() ? 1 : 0;
    }
  }
  run.wall_s = seconds_since(start);
  return run;
}

frogger::ClientOptions client_options(const std::string& target) {
  frogger::ClientOptions options;
  options.target = target;
  options.connect_timeout = std::chrono::milliseconds(30000);
  return options;
}

std::vector<std::string> server_args(int threads) {
  return {"--address", "127.0.0.1:0", "--metrics-address", "off", "--threads", std::to_string(threads),
          "--log-level", "error", "--queue-limit", "100000"};
}

}  // namespace

int main(int argc, char** argv) {
  std::string object_name = "box";
  int n = 256;
  int max_evaluations = 1000;
  int singles = 32;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--object") object_name = argv[i + 1];
    else if (flag == "--n") n = std::atoi(argv[i + 1]);
    else if (flag == "--max-evaluations") max_evaluations = std::atoi(argv[i + 1]);
    else if (flag == "--singles") singles = std::atoi(argv[i + 1]);
    else {
      std::cerr << "unknown flag " << flag << "\n";
      return 2;
    }
  }
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = -1;
  std::cout << "bench_server_load: allegro_rh on '" << object_name << "', " << n << " candidates, maxeval "
            << max_evaluations << "; load average " << load[0] << " " << load[1] << " " << load[2] << "\n";

  const frogger::RobotModelPtr robot = frogger::load_builtin_robot("allegro_rh");
  const auto object = frogger::load_builtin_object(object_name);
  v1::RefineRequest base;
  base.set_robot_id("allegro_rh");
  base.set_object_id(object_name);
  base.mutable_options()->set_seed(1);
  base.mutable_options()->set_max_evaluations(static_cast<std::uint32_t>(max_evaluations));
  const frogger::RefineOptions options =
      frogger::server::to_engine_options(frogger::server::to_refine_settings(base.options(), "options"));
  const auto scene = frogger::RefineScene::create(robot, object, Eigen::Isometry3d::Identity(), options);

  // The candidates: heuristic samples, candidate i from candidate_seed(1, i).
  const frogger::HeuristicSampler sampler = frogger::make_sampler(*scene);
  frogger::SamplerWorkspace sampler_workspace(*robot);
  std::vector<v1::Candidate> candidates;
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 rng(frogger::candidate_seed(1, static_cast<std::uint64_t>(i)));
    const frogger::InitialGuess guess = sampler.sample(rng, sampler_workspace);
    const Eigen::VectorXd q = frogger::server::absolute_q(*robot, guess.q, guess.base.q_WB.normalized().toRotationMatrix());
    candidates.emplace_back().mutable_q()->mutable_values()->Assign(q.data(), q.data() + q.size());
  }

  // 1. In-process, one thread, warm workspace.
  frogger::RefineWorkspace workspace(scene);
  (void)frogger::refine(workspace, frogger::server::to_configuration(*robot, candidates[0], "c"));
  auto start = Clock::now();
  int local_feasible = 0;
  for (int i = 0; i < n; ++i) {
    frogger::RefineControls controls;
    controls.seed = frogger::candidate_seed(1, static_cast<std::uint64_t>(i));
    const auto result = frogger::refine(
        workspace, frogger::server::to_configuration(*robot, candidates[static_cast<std::size_t>(i)], "c"), controls);
    local_feasible += result.feasible() ? 1 : 0;
  }
  const double local_s = seconds_since(start);
  const double local_throughput = n / local_s;
  std::cout << std::fixed << std::setprecision(3) << "in-process 1 thread: " << local_s << " s, "
            << std::setprecision(1) << local_throughput << " candidates/s, feasible " << local_feasible << "/" << n
            << "\n";

  // 2. Server, 1 worker: overhead at batch n.
  {
    frogger::testing::ServerProcess server(server_args(1));
    frogger::Client client(client_options(server.target()));
    run_batches(client, base, {candidates.begin(), candidates.begin() + std::min(n, 4)}, 4);  // warm-up
    const Run run = run_batches(client, base, candidates, static_cast<std::size_t>(n));
    std::cout << std::setprecision(3) << "server 1 worker, batch " << n << ": " << run.wall_s << " s, overhead "
              << std::setprecision(2) << 100.0 * (run.wall_s / local_s - 1.0) << " % per candidate vs in-process"
              << ", feasible " << run.feasible << "/" << n << "\n";
    server.terminate(std::chrono::seconds(30));
  }

  // 3. Server, 2 workers: batches of 1, 16, n.
  frogger::testing::ServerProcess server(server_args(2));
  frogger::Client client(client_options(server.target()));
  run_batches(client, base, {candidates.begin(), candidates.begin() + std::min(n, 4)}, 2);  // warm-up
  std::cout << "server 2 workers:\n"
            << "  batch  candidates  throughput/s  call p50 s  call p99 s  cand p50 s  cand p99 s\n";
  for (std::size_t batch : {std::size_t{1}, std::size_t{16}, static_cast<std::size_t>(n)}) {
    const std::size_t count = batch == 1 ? static_cast<std::size_t>(std::min(singles, n))
                                         : std::max(batch, static_cast<std::size_t>(std::min(n, 64)));
    const std::vector<v1::Candidate> subset(candidates.begin(),
                                            candidates.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(count, candidates.size())));
    const Run run = run_batches(client, base, subset, batch);
    const double throughput = static_cast<double>(subset.size()) / run.wall_s;
    std::cout << std::setw(7) << batch << std::setw(12) << subset.size() << std::setw(14) << std::setprecision(1)
              << throughput << std::setprecision(4) << std::setw(12) << percentile(run.call_latencies_s, 0.5)
              << std::setw(12) << percentile(run.call_latencies_s, 0.99) << std::setw(12)
              << percentile(run.candidate_times_s, 0.5) << std::setw(12) << percentile(run.candidate_times_s, 0.99)
              << "\n";
    if (batch == static_cast<std::size_t>(n)) {
      std::cout << std::setprecision(2) << "batch " << n << " with 2 workers / in-process 1 thread: "
                << throughput / local_throughput << "x (target >= 1.8x)\n";
    }
  }
  server.terminate(std::chrono::seconds(30));
  return 0;
}
