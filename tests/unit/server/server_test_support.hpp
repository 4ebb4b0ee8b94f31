#pragma once
// Shared by the server tests: an in-process GraspServer on an ephemeral loopback port, a stub,
// and test solvers (they never pretend to refine: they echo inputs or sleep, to exercise the
// plumbing — ordering, indices, queue limits, cancellation).

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <spdlog/sinks/null_sink.h>

#include "frogger/v1/frogger.grpc.pb.h"
#include "grasp_server.hpp"

namespace frogger::server::testing {

inline std::string read_asset(const std::string& relative) {
  std::ifstream file(std::string(FROGGER_ASSETS_DIR) + "/" + relative);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// Echoes the candidate back: q = [base position, base rotation vector, joints], feasible.
/// `delay` per call, polling the stop signal (as a real solver between iterations).
class EchoSolver : public CandidateSolver {
 public:
  explicit EchoSolver(std::chrono::milliseconds delay = std::chrono::milliseconds(0))
      : delay_(delay) {}

  SolveOutcome refine(const CandidateJob& job, const StopSignal& stop) override {
    ++calls;
    const int now = ++running;
    int seen = max_running.load();
    while (now > seen && !max_running.compare_exchange_weak(seen, now)) {
    }
    const auto end = std::chrono::steady_clock::now() + delay_;
    while (std::chrono::steady_clock::now() < end && !stop.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    SolveOutcome outcome;
    const Eigen::AngleAxisd rotation(job.configuration.base.q_WB);
    if (job.robot->has_floating_base()) {
      for (int i = 0; i < 3; ++i) outcome.result.add_q(job.configuration.base.p_WB[i]);
      for (int i = 0; i < 3; ++i) outcome.result.add_q(rotation.angle() * rotation.axis()[i]);
    }
    for (double v : job.configuration.joint_positions) outcome.result.add_q(v);
    outcome.result.set_feasible(true);
    --running;
    return outcome;
  }
  SolveOutcome evaluate(const CandidateJob& job, const StopSignal& stop) override {
    return refine(job, stop);
  }
  SolveOutcome generate_trial(const CandidateJob& job, const StopSignal& stop) override {
    SolveOutcome outcome = refine(job, stop);
    outcome.result.set_feasible(job.index % 2 == 0);  // every other trial succeeds
    outcome.solves = 2;
    return outcome;
  }

  std::atomic<int> calls{0};
  std::atomic<int> running{0};
  std::atomic<int> max_running{0};

 private:
  std::chrono::milliseconds delay_;
};

inline ServerConfig test_config(std::size_t threads = 2) {
  ServerConfig config = default_server_config();
  config.address = "127.0.0.1:0";
  config.metrics_address = "off";
  config.preload_builtins = false;
  config.threads = threads;
  config.log_level = "off";
  return config;
}

/// A started server, a channel and a stub.
struct TestServer {
  explicit TestServer(ServerConfig config, std::shared_ptr<CandidateSolver> solver = nullptr)
      : server(std::move(config), std::move(solver),
               std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>())) {
    server.start();
    channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
    stub = frogger::v1::GraspService::NewStub(channel);
  }

  /// Registers assets/robots/allegro_rh over the wire; returns its id.
  std::string register_allegro(grpc::ClientContext* context = nullptr) {
    frogger::v1::RegisterRobotRequest request;
    request.set_urdf(read_asset("robots/allegro_rh/allegro_rh.urdf"));
    request.set_hand_spec(read_asset("robots/allegro_rh/allegro_rh.hand.json"));
    frogger::v1::RegisterRobotResponse response;
    grpc::ClientContext local;
    const grpc::Status status = stub->RegisterRobot(context ? context : &local, request, &response);
    if (!status.ok()) throw std::runtime_error("RegisterRobot: " + status.error_message());
    return response.robot_id();
  }

  std::string register_sphere(double radius, grpc::ClientContext* context = nullptr) {
    frogger::v1::RegisterObjectRequest request;
    request.mutable_primitive()->mutable_sphere()->set_radius(radius);
    frogger::v1::RegisterObjectResponse response;
    grpc::ClientContext local;
    const grpc::Status status = stub->RegisterObject(context ? context : &local, request, &response);
    if (!status.ok()) throw std::runtime_error("RegisterObject: " + status.error_message());
    return response.object_id();
  }

  GraspServer server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<frogger::v1::GraspService::Stub> stub;
};

}  // namespace frogger::server::testing
