// The real frogger-server with the engine behind it, driven through frogger::Client (label
// integration): results equal the in-process engine's bit for bit, concurrent clients and
// streams get their own answers, bad input and cancellation leave the server serving at full
// speed, SIGTERM mid-batch exits 0, and a fresh replica gets the client's models re-registered.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "channel_config.hpp"
#include "engine_candidate_solver.hpp"
#include "engine_result_conversion.hpp"
#include "frogger/client/client.hpp"
#include "model_registry.hpp"
#include "object/builtin_objects.hpp"
#include "proto_conversions.hpp"
#include "refine/trial_loop.hpp"
#include "robot/builtin_robots.hpp"
#include "server_process.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <csignal>
#include <cstdio>

// Last: httplib.h's system headers break Eigen's templates when included before them.
#include <httplib.h>

namespace frogger {
namespace {

using frogger::testing::ServerProcess;
using Clock = std::chrono::steady_clock;

std::vector<std::string> server_args(const std::string& address = "127.0.0.1:0") {
  return {"--address", address, "--metrics-address", "off", "--threads", "2", "--log-level", "error",
          "--drain-timeout", "10"};
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Fast solves: a small evaluation budget keeps every test short; determinism does not care.
v1::RefineOptions fast_options(std::uint64_t seed, std::uint32_t max_evaluations = 40) {
  v1::RefineOptions options;
  options.set_seed(seed);
  options.set_max_evaluations(max_evaluations);
  return options;
}

// `count` heuristic initial guesses for robot/object at X_WO = identity, in the API's q form.
std::vector<v1::Candidate> sampled_candidates(const RobotModelPtr& robot, const std::shared_ptr<const ObjectModel>& object,
                                              int count, std::uint64_t seed) {
  const RefineScenePtr scene = RefineScene::create(robot, object, Eigen::Isometry3d::Identity(), RefineOptions{});
  const HeuristicSampler sampler = make_sampler(*scene);
  SamplerWorkspace workspace(*robot);
  std::vector<v1::Candidate> candidates;
  for (int i = 0; i < count; ++i) {
    std::mt19937_64 rng(candidate_seed(seed, static_cast<std::uint64_t>(i)));
    const InitialGuess guess = sampler.sample(rng, workspace);
    const Eigen::VectorXd q = server::absolute_q(*robot, guess.q, guess.base.q_WB.normalized().toRotationMatrix());
    candidates.emplace_back().mutable_q()->mutable_values()->Assign(q.data(), q.data() + q.size());
  }
  return candidates;
}

class EngineServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess(server_args());
    ASSERT_FALSE(server_->target().empty()) << "frogger-server did not start";
    allegro_ = load_builtin_robot("allegro_rh");
    barrett_ = load_builtin_robot("barrett_bh280");
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->terminate(std::chrono::seconds(20)), 0);
    delete server_;
    server_ = nullptr;
  }
  static ClientOptions client_options() {
    ClientOptions options;
    options.target = server_->target();
    options.connect_timeout = std::chrono::milliseconds(10000);
    return options;
  }

  static inline ServerProcess* server_ = nullptr;
  static inline RobotModelPtr allegro_;
  static inline RobotModelPtr barrett_;
};

TEST_F(EngineServer, RefineOfARegisteredMeshEqualsTheInProcessEngine) {
  Client client(client_options());
  const std::string bytes = read_bytes(std::string(FROGGER_ASSETS_DIR) + "/objects/box.obj");
  ASSERT_FALSE(bytes.empty());
  v1::ObjectInfo info;
  const std::string object_id = client.register_object_bytes(bytes, "obj", 1.0, &info);
  EXPECT_TRUE(object_id.starts_with("sha256:"));
  EXPECT_GT(info.report().num_triangles(), 0u);

  // The in-process side builds the object the way the server does (same registry code).
  server::ModelRegistry registry(std::size_t{1} << 30);
  server::MeshObjectSource source;
  source.bytes = bytes;
  source.format = "obj";
  const auto object = registry.register_object(source).entry.model;
  EXPECT_EQ(registry.register_object(source).entry.id, object_id);

  const std::uint64_t seed = 7;
  v1::RefineRequest request;
  request.set_robot_id("allegro_rh");
  request.set_object_id(object_id);
  *request.mutable_options() = fast_options(seed);
  for (v1::Candidate& candidate : sampled_candidates(allegro_, object, 6, seed)) {
    *request.add_candidates() = std::move(candidate);
  }
  const std::vector<v1::GraspResult> remote = client.refine(request);
  ASSERT_EQ(remote.size(), 6u);

  const server::RefineSettings settings = server::to_refine_settings(request.options(), "options");
  RefineWorkspace workspace(
      RefineScene::create(allegro_, object, Eigen::Isometry3d::Identity(), server::to_engine_options(settings)));
  for (int i = 0; i < request.candidates_size(); ++i) {
    SCOPED_TRACE("candidate " + std::to_string(i));
    RefineControls controls;
    controls.seed = candidate_seed(seed, static_cast<std::uint64_t>(i));
    const RefineResult local =
        refine(workspace, server::to_configuration(*allegro_, request.candidates(i), "c"), controls);
    const Eigen::VectorXd q = server::absolute_q(*allegro_, local.q, local.R_ref);
    const v1::GraspResult& r = remote[static_cast<std::size_t>(i)];
    EXPECT_EQ(r.candidate_index(), static_cast<std::uint32_t>(i));
    ASSERT_EQ(r.q_size(), q.size());
    for (int k = 0; k < q.size(); ++k) EXPECT_EQ(r.q(k), q[k]) << "coordinate " << k;
    EXPECT_EQ(r.feasible(), local.feasible());
    EXPECT_EQ(r.normalized_min_weight(), local.evaluation.normalized_min_weight);
    EXPECT_EQ(r.nlopt_status(), local.nlopt_status);
    EXPECT_EQ(r.function_evaluations(), static_cast<std::uint32_t>(local.evaluations));
    // The solve's profile travels end to end: counts equal the in-process solve's, times are a split.
    EXPECT_EQ(r.iterations(), static_cast<std::uint32_t>(local.iterations));
    EXPECT_GE(r.iterations(), 1u);
    EXPECT_LE(r.iterations(), r.function_evaluations());
    ASSERT_TRUE(r.has_profile());
    const v1::SolveProfile& profile = r.profile();
    EXPECT_EQ(profile.constraint_evaluations(), static_cast<std::uint32_t>(local.constraint_evaluations));
    for (const double t : {profile.setup_time(), profile.kinematics_time(), profile.sdf_time(), profile.metric_time(),
                           profile.collision_time(), profile.callback_time(), profile.nlopt_time()}) {
      EXPECT_GE(t, 0.0);
    }
    EXPECT_LE(profile.kinematics_time() + profile.sdf_time() + profile.metric_time() + profile.collision_time(),
              profile.callback_time());
    EXPECT_NEAR(profile.callback_time() + profile.nlopt_time(), r.solve_time(), 1e-9);
    EXPECT_EQ(profile.sample_time(), 0.0);  // Refine does not sample
    EXPECT_EQ(r.contacts_size(), static_cast<int>(allegro_->fingertips().size()));
    EXPECT_GT(r.solve_time(), 0.0);
  }
}

TEST_F(EngineServer, ConcurrentClientsWithMixedModelsGetTheirOwnAnswers) {
  struct Job {
    std::string robot;
    std::string object;
    v1::RefineRequest request;
    std::vector<v1::GraspResult> expected;
  };
  const std::vector<std::pair<std::string, std::string>> mixes{
      {"allegro_rh", "analytic_sphere"}, {"barrett_bh280", "analytic_box"},
      {"allegro_rh", "analytic_capsule"}, {"barrett_bh280", "analytic_sphere"}};
  std::vector<Job> jobs;
  Client serial(client_options());
  for (int c = 0; c < 8; ++c) {
    const auto& [robot_name, object_name] = mixes[static_cast<std::size_t>(c) % mixes.size()];
    Job job{robot_name, object_name, {}, {}};
    job.request.set_robot_id(robot_name);
    job.request.set_object_id(object_name);
    *job.request.mutable_options() = fast_options(100 + static_cast<std::uint64_t>(c), 20);
    const RobotModelPtr& robot = robot_name == "allegro_rh" ? allegro_ : barrett_;
    for (v1::Candidate& candidate : sampled_candidates(robot, load_builtin_object(object_name), 16, static_cast<std::uint64_t>(c))) {
      *job.request.add_candidates() = std::move(candidate);
    }
    job.expected = serial.refine(job.request);  // the reference, one request at a time
    jobs.push_back(std::move(job));
  }
  std::vector<std::vector<v1::GraspResult>> answers(jobs.size());
  std::vector<std::thread> threads;
  for (std::size_t c = 0; c < jobs.size(); ++c) {
    threads.emplace_back([&, c] {
      Client client(client_options());
      answers[c] = client.refine(jobs[c].request);
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (std::size_t c = 0; c < jobs.size(); ++c) {
    SCOPED_TRACE("client " + std::to_string(c) + " " + jobs[c].robot + "/" + jobs[c].object);
    ASSERT_EQ(answers[c].size(), 16u);
    const std::size_t nq = jobs[c].robot == "allegro_rh" ? static_cast<std::size_t>(allegro_->nq())
                                                         : static_cast<std::size_t>(barrett_->nq());
    for (std::size_t i = 0; i < answers[c].size(); ++i) {
      const v1::GraspResult& got = answers[c][i];
      const v1::GraspResult& want = jobs[c].expected[i];
      EXPECT_EQ(got.candidate_index(), i);
      ASSERT_EQ(static_cast<std::size_t>(got.q_size()), nq);
      for (int k = 0; k < got.q_size(); ++k) EXPECT_EQ(got.q(k), want.q(k));
      EXPECT_EQ(got.contacts(0).fingertip(), want.contacts(0).fingertip());
    }
  }
}

TEST_F(EngineServer, RefineStreamWithManyInFlightAnswersEveryIndexOnce) {
  Client client(client_options());
  v1::RefineRequest batch;
  batch.set_robot_id("allegro_rh");
  batch.set_object_id("analytic_sphere");
  *batch.mutable_options() = fast_options(3, 20);
  std::vector<v1::Candidate> candidates = sampled_candidates(allegro_, load_builtin_object("analytic_sphere"), 24, 3);
  for (const v1::Candidate& candidate : candidates) *batch.add_candidates() = candidate;
  const std::vector<v1::GraspResult> expected = client.refine(batch);
  // Candidate 24 is malformed: answered in band, the others go on.
  candidates.emplace_back().mutable_q()->add_values(1.0);

  v1::RefineSetup setup;
  setup.set_robot_id(batch.robot_id());
  setup.set_object_id(batch.object_id());
  *setup.mutable_options() = batch.options();
  std::map<std::uint32_t, v1::RefineStreamResponse> answers;
  client.refine_stream(setup, candidates, 12, [&](const v1::RefineStreamResponse& answer) {
    EXPECT_TRUE(answers.emplace(answer.candidate_index(), answer).second) << "index twice";
  });
  ASSERT_EQ(answers.size(), candidates.size());
  for (std::uint32_t i = 0; i < 24; ++i) {
    ASSERT_TRUE(answers[i].has_result()) << i << ": " << answers[i].error().message();
    EXPECT_EQ(answers[i].result().candidate_index(), i);
    for (int k = 0; k < expected[i].q_size(); ++k) EXPECT_EQ(answers[i].result().q(k), expected[i].q(k));
  }
  ASSERT_TRUE(answers[24].has_error());
  EXPECT_EQ(answers[24].error().code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
  EXPECT_NE(answers[24].error().message().find("candidate.q"), std::string::npos);
}

TEST_F(EngineServer, GarbageMeshAndBadCandidatesBetweenGoodRequestsLeaveTheServerServing) {
  Client client(client_options());
  v1::RefineRequest good;
  good.set_robot_id("allegro_rh");
  good.set_object_id("analytic_box");
  *good.mutable_options() = fast_options(1, 10);
  *good.add_candidates() = sampled_candidates(allegro_, load_builtin_object("analytic_box"), 1, 1)[0];
  EXPECT_EQ(client.refine(good).size(), 1u);
  try {
    client.register_object_bytes("this is not a mesh \x01\x02\x03", "obj");
    FAIL() << "garbage mesh accepted";
  } catch (const ClientError& error) {
    EXPECT_EQ(error.code(), grpc::StatusCode::INVALID_ARGUMENT) << error.what();
    EXPECT_FALSE(error.server_message().empty());
  }
  v1::RefineRequest nan = good;
  nan.mutable_candidates(0)->mutable_q()->set_values(7, std::nan(""));
  try {
    client.refine(nan);
    FAIL() << "NaN accepted";
  } catch (const ClientError& error) {
    EXPECT_EQ(error.code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(error.server_message().find("candidates[0].q[7]"), std::string::npos) << error.what();
  }
  v1::RefineRequest unknown = good;
  unknown.set_object_id("sha256:0000");
  try {
    client.refine(unknown);
    FAIL() << "unknown object accepted";
  } catch (const ClientError& error) {
    EXPECT_EQ(error.code(), grpc::StatusCode::NOT_FOUND);
  }
  EXPECT_EQ(client.refine(good).size(), 1u);
  EXPECT_TRUE(client.healthy());
}

TEST_F(EngineServer, RegisteredRobotFilesRefineLikeTheBuiltin) {
  Client client(client_options());
  const std::string dir = std::string(FROGGER_ASSETS_DIR) + "/robots/allegro_rh/";
  const std::string robot_id = client.register_robot_files(dir + "allegro_rh.urdf", dir + "allegro_rh.hand.json");
  EXPECT_TRUE(robot_id.starts_with("sha256:"));
  const v1::RobotInfo info = client.get_robot(robot_id);
  EXPECT_EQ(info.coordinate_names_size(), allegro_->nq());
  v1::RefineRequest request;
  request.set_robot_id(robot_id);
  request.set_object_id("analytic_sphere");
  *request.mutable_options() = fast_options(4, 15);
  *request.add_candidates() = sampled_candidates(allegro_, load_builtin_object("analytic_sphere"), 1, 4)[0];
  const v1::GraspResult registered = client.refine(request).at(0);
  request.set_robot_id("allegro_rh");
  const v1::GraspResult builtin = client.refine(request).at(0);
  for (int k = 0; k < builtin.q_size(); ++k) EXPECT_EQ(registered.q(k), builtin.q(k));
}

TEST_F(EngineServer, EvaluateAndGenerateUseTheEngine) {
  Client client(client_options());
  v1::RefineRequest refine;
  refine.set_robot_id("allegro_rh");
  refine.set_object_id("analytic_sphere");
  *refine.mutable_options() = fast_options(5, 40);
  *refine.add_candidates() = sampled_candidates(allegro_, load_builtin_object("analytic_sphere"), 1, 5)[0];
  const v1::GraspResult refined = client.refine(refine).at(0);

  v1::EvaluateRequest evaluate;
  evaluate.set_robot_id("allegro_rh");
  evaluate.set_object_id("analytic_sphere");
  *evaluate.mutable_options() = refine.options();
  evaluate.add_grasps()->mutable_q()->mutable_values()->Assign(refined.q().begin(), refined.q().end());
  const v1::GraspResult evaluated = client.evaluate(evaluate).at(0);
  EXPECT_EQ(evaluated.feasible(), refined.feasible());
  EXPECT_NEAR(evaluated.normalized_min_weight(), refined.normalized_min_weight(), 1e-9);
  EXPECT_EQ(evaluated.nlopt_status(), 0);

  v1::GenerateRequest generate;
  generate.set_robot_id("allegro_rh");
  generate.set_object_id("analytic_sphere");
  *generate.mutable_options() = fast_options(9, 200);
  generate.mutable_options()->set_max_solves_per_trial(3);
  generate.set_num_grasps(2);
  generate.set_time_limit(20.0);
  int streamed = 0;
  const auto grasps = client.generate(generate, [&](const v1::GenerateResponse&) { ++streamed; });
  EXPECT_EQ(static_cast<int>(grasps.size()), streamed);
  EXPECT_LE(grasps.size(), 2u);
  for (const v1::GenerateResponse& grasp : grasps) {
    EXPECT_TRUE(grasp.result().feasible());
    EXPECT_GE(grasp.solves(), 1u);
  }
}

TEST_F(EngineServer, DeadlineAndCancellationStopABatchAndTheNextIsServedAtFullSpeed) {
  Client client(client_options());
  v1::RefineRequest small;
  small.set_robot_id("allegro_rh");
  small.set_object_id("analytic_sphere");
  *small.mutable_options() = fast_options(11, 20);
  const auto pool = sampled_candidates(allegro_, load_builtin_object("analytic_sphere"), 4, 11);
  for (const v1::Candidate& candidate : pool) *small.add_candidates() = candidate;
  auto start = Clock::now();
  client.refine(small);
  const double baseline_s = seconds_since(start);

  v1::RefineRequest big = small;
  big.mutable_options()->set_max_evaluations(2000);
  big.mutable_options()->set_xtol_rel(1e-12);
  big.mutable_options()->set_xtol_abs(1e-12);
  for (int i = 0; i < 60; ++i) *big.add_candidates() = pool[static_cast<std::size_t>(i) % pool.size()];

  // Deadline.
  ClientOptions short_deadline = client_options();
  short_deadline.call_timeout = std::chrono::milliseconds(300);
  Client hurried(short_deadline);
  start = Clock::now();
  try {
    hurried.refine(big);
    FAIL() << "a 64-candidate batch finished within 300 ms";
  } catch (const ClientError& error) {
    EXPECT_EQ(error.code(), grpc::StatusCode::DEADLINE_EXCEEDED) << error.what();
  }
  EXPECT_LT(seconds_since(start), 2.0);

  // Cancellation.
  {
    auto stub = v1::GraspService::NewStub(client.channel());
    grpc::ClientContext context;
    v1::RefineResponse response;
    std::thread canceller([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      context.TryCancel();
    });
    const grpc::Status status = stub->Refine(&context, big, &response);
    canceller.join();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED);
  }

  // The workers are free again: the small batch takes about as long as before.
  start = Clock::now();
  EXPECT_EQ(client.refine(small).size(), 4u);
  EXPECT_LT(seconds_since(start), 3.0 * baseline_s + 0.3) << "baseline " << baseline_s << " s";
}

TEST(EngineServerLifecycle, SigtermDuringABatchExitsZeroAndAFreshReplicaGetsModelsAgain) {
  auto server = std::make_unique<ServerProcess>(server_args());
  ASSERT_FALSE(server->target().empty());
  const std::string port = server->target().substr(server->target().rfind(':') + 1);
  ClientOptions options;
  options.target = server->target();
  options.connect_timeout = std::chrono::milliseconds(10000);
  Client client(options);
  v1::ObjectInfo info;
  v1::RegisterObjectRequest primitive;
  primitive.mutable_primitive()->mutable_sphere()->set_radius(0.04);
  const std::string object_id = client.register_object(primitive, &info);

  v1::RefineRequest batch;
  batch.set_robot_id("allegro_rh");
  batch.set_object_id(object_id);
  *batch.mutable_options() = fast_options(2, 60);
  const auto candidates = sampled_candidates(load_builtin_robot("allegro_rh"), load_builtin_object("analytic_sphere"), 2, 2);
  for (int i = 0; i < 32; ++i) *batch.add_candidates() = candidates[static_cast<std::size_t>(i) % 2];

  std::atomic<bool> done{false};
  grpc::StatusCode code = grpc::StatusCode::OK;
  std::size_t results = 0;
  std::thread caller([&] {
    try {
      results = client.refine(batch).size();
    } catch (const ClientError& error) {
      code = error.code();
    }
    done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_EQ(server->terminate(std::chrono::seconds(20)), 0);
  caller.join();
  // Drained: every result delivered, or a clear status (never a hang).
  if (code == grpc::StatusCode::OK) {
    EXPECT_EQ(results, 32u);
  } else {
    EXPECT_TRUE(code == grpc::StatusCode::UNAVAILABLE || code == grpc::StatusCode::CANCELLED)
        << static_cast<int>(code);
  }

  // A fresh replica on the same port has an empty cache: the client registers the object again.
  server = std::make_unique<ServerProcess>(server_args("127.0.0.1:" + port));
  ASSERT_FALSE(server->target().empty()) << "port " << port << " could not be reused";
  batch.mutable_candidates()->DeleteSubrange(2, 30);
  const std::vector<v1::GraspResult> again = client.refine(batch);
  EXPECT_EQ(again.size(), 2u);
  EXPECT_EQ(server->terminate(std::chrono::seconds(20)), 0);
}

// A TCP port nothing listens on now (for a replica's metrics endpoint).
int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  close(fd);
  return ntohs(address.sin_port);
}

// The value of the counter `key` on a replica's metrics endpoint, 0 when absent, -1 when the
// endpoint does not answer.
long metrics_counter(int metrics_port, const std::string& key) {
  httplib::Client http("127.0.0.1", metrics_port);
  http.set_connection_timeout(2);
  const auto response = http.Get("/metrics");
  if (!response || response->status != 200) return -1;
  const auto at = response->body.find(key + " ");
  return at == std::string::npos ? 0 : std::stol(response->body.substr(at + key.size() + 1));
}

// Candidates a replica has refined.
long refined_candidates(int metrics_port) {
  return metrics_counter(metrics_port, "frogger_candidate_duration_seconds_count{kind=\"refine\"}");
}

// ListModels calls a replica has answered.
long answered_list_models(int metrics_port) {
  return metrics_counter(metrics_port, "frogger_requests_total{method=\"ListModels\",code=\"OK\"}");
}

// Starts `count` replicas (one worker each) with their own metrics ports; `targets` becomes the
// replica list of their addresses.
void start_replicas(int count, std::vector<int>& metrics_ports, std::vector<std::unique_ptr<ServerProcess>>& replicas,
                    std::string& targets) {
  for (int r = 0; r < count; ++r) {
    metrics_ports.push_back(free_port());
    replicas.push_back(std::make_unique<ServerProcess>(std::vector<std::string>{
        "--address", "127.0.0.1:0", "--metrics-address", "127.0.0.1:" + std::to_string(metrics_ports.back()),
        "--threads", "1", "--log-level", "error"}));
    ASSERT_FALSE(replicas.back()->target().empty());
    targets += (targets.empty() ? "" : ",") + replicas.back()->target();
  }
}

// Calls ListModels until every replica has answered one (round_robin spreads only over READY
// subchannels, so on a loaded machine a replica still connecting would get no calls), at most 30 s.
void wait_until_each_replica_answered(Client& client, const std::vector<int>& metrics_ports) {
  const auto connect_deadline = Clock::now() + std::chrono::seconds(30);
  for (bool all = false; !all && Clock::now() < connect_deadline;) {
    client.list_models();
    all = true;
    for (int port : metrics_ports) all = all && answered_list_models(port) > 0;
  }
}

// Registers a 6 x 6 x 10 cm box through `client` (one replica gets it) and returns a Refine
// request of `count` allegro_rh candidates sampled on it (seed 5).
v1::RefineRequest register_box_and_sample(Client& client, int count, const v1::RefineOptions& options) {
  v1::RegisterObjectRequest box;
  box.mutable_primitive()->mutable_box()->mutable_size()->set_x(0.06);
  box.mutable_primitive()->mutable_box()->mutable_size()->set_y(0.06);
  box.mutable_primitive()->mutable_box()->mutable_size()->set_z(0.1);
  v1::RefineRequest request;
  request.set_robot_id("allegro_rh");
  request.set_object_id(client.register_object(box));
  *request.mutable_options() = options;
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  for (v1::Candidate& candidate :
       sampled_candidates(robot, ObjectModel::from_primitive(Primitive::box(Eigen::Vector3d(0.06, 0.06, 0.1))), count, 5)) {
    *request.add_candidates() = std::move(candidate);
  }
  return request;
}

// Scale-out on loopback with the C++ client: three replicas behind one round_robin channel
// (a target list), 300 candidates in chunks, one replica SIGKILLed mid-batch. Every candidate
// gets exactly one result, the one a single replica computes, and every replica served some.
TEST(ClientScaleOut, BatchSurvivesAReplicaKilledMidBatch) {
  constexpr int kCandidates = 300;
  constexpr std::size_t kChunk = 10;
  std::vector<int> metrics_ports;
  std::vector<std::unique_ptr<ServerProcess>> replicas;
  std::string targets;
  ASSERT_NO_FATAL_FAILURE(start_replicas(3, metrics_ports, replicas, targets));
  ClientOptions options;
  options.target = targets;
  options.connect_timeout = std::chrono::seconds(20);
  Client client(options);
  // Every subchannel connected: round_robin spreads only over READY ones, so on a loaded machine
  // a replica still connecting would get none of the batch. Call until each has answered one.
  wait_until_each_replica_answered(client, metrics_ports);
  for (int port : metrics_ports) ASSERT_GT(answered_list_models(port), 0) << "replica with metrics port " << port << " never answered";
  // Reaches one replica: the others answer NOT_FOUND and the client registers it again there.
  const v1::RefineRequest request = register_box_and_sample(client, kCandidates, fast_options(3, 25));

  std::vector<v1::GraspResult> results;
  std::exception_ptr error;
  std::thread batch([&] {
    try {
      results = client.refine_chunked(request, ChunkOptions{kChunk, 6, 8});
    } catch (...) {
      error = std::current_exception();
    }
  });
  const int victim = 2;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (refined_candidates(metrics_ports[victim]) < static_cast<long>(3 * kChunk) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const long served_by_victim = refined_candidates(metrics_ports[victim]);
  EXPECT_GE(served_by_victim, static_cast<long>(3 * kChunk));
  kill(replicas[victim]->pid(), SIGKILL);
  batch.join();
  if (error) std::rethrow_exception(error);

  ASSERT_EQ(results.size(), static_cast<std::size_t>(kCandidates));
  for (int i = 0; i < kCandidates; ++i) EXPECT_EQ(results[static_cast<std::size_t>(i)].candidate_index(), static_cast<std::uint32_t>(i));
  const long survivor_a = refined_candidates(metrics_ports[0]);
  const long survivor_b = refined_candidates(metrics_ports[1]);
  EXPECT_GT(survivor_a, 0);
  EXPECT_GT(survivor_b, 0);
  EXPECT_GE(survivor_a + survivor_b + served_by_victim, kCandidates);
  std::printf("candidates refined per replica: %ld, %ld, %ld (killed)\n", survivor_a, survivor_b, served_by_victim);

  // The same chunks on one replica give the same results.
  ClientOptions single_options;
  single_options.target = replicas[0]->target();
  Client single(single_options);
  const std::vector<v1::GraspResult> reference = single.refine_chunked(request, ChunkOptions{kChunk, 2, 1});
  for (int i = 0; i < kCandidates; ++i) {
    const v1::GraspResult& got = results[static_cast<std::size_t>(i)];
    const v1::GraspResult& want = reference[static_cast<std::size_t>(i)];
    ASSERT_EQ(got.q_size(), want.q_size());
    for (int k = 0; k < got.q_size(); ++k) EXPECT_EQ(got.q(k), want.q(k)) << "candidate " << i;
    EXPECT_EQ(got.feasible(), want.feasible());
  }
  // The survivors shut down cleanly after SIGTERM (the victim was SIGKILLed).
  for (int r = 0; r < 3; ++r) {
    if (r != victim) {
      EXPECT_EQ(replicas[static_cast<std::size_t>(r)]->terminate(std::chrono::seconds(20)), 0) << "replica " << r;
    }
  }
}

// A model registered once through a round_robin channel reaches one replica. Sequential
// one-candidate calls then hit each replica in turn: the first that lacks the model answers
// NOT_FOUND, and the client must register it on that replica (it registers on every replica of
// the target), not through the channel (which lands on the next replica, and the retry on a
// third, so that one replica would never get it). A dead replica in the list is skipped.
TEST(ClientScaleOut, SequentialCallsReachEveryReplicaAfterOneRegistration) {
  std::vector<int> metrics_ports;
  std::vector<std::unique_ptr<ServerProcess>> replicas;
  std::string targets;
  ASSERT_NO_FATAL_FAILURE(start_replicas(3, metrics_ports, replicas, targets));
  const std::string dead = "127.0.0.1:" + std::to_string(free_port());  // nothing listens there
  ClientOptions options;
  options.target = targets + "," + dead;
  options.connect_timeout = std::chrono::seconds(20);
  Client client(options);
  wait_until_each_replica_answered(client, metrics_ports);
  const v1::RefineRequest request = register_box_and_sample(client, 1, fast_options(1, 10));
  // Nine calls: round_robin gives each live replica three first attempts.
  for (int call = 0; call < 9; ++call) ASSERT_EQ(client.refine(request).size(), 1u) << "call " << call;
  for (std::size_t r = 0; r < replicas.size(); ++r) {
    EXPECT_GT(refined_candidates(metrics_ports[r]), 0) << "replica " << r << " never refined";
    ClientOptions one;
    one.target = replicas[r]->target();
    Client direct(one);
    const v1::ListModelsResponse models = direct.list_models();
    bool has_box = false;
    for (const v1::ObjectInfo& object : models.objects()) has_box = has_box || object.object_id() == request.object_id();
    EXPECT_TRUE(has_box) << "replica " << r << " lacks the object";
  }
  // With no call in flight a replica exits at once after SIGTERM (drain period 0 here), though
  // this client still holds idle connections to it: the server does not wait for idle clients
  // to close them (gRPC's Shutdown(deadline) alone waited up to --drain-timeout, 20 s).
  for (std::size_t r = 0; r < replicas.size(); ++r) {
    EXPECT_EQ(replicas[r]->terminate(std::chrono::seconds(10)), 0) << "replica " << r;
  }
}

TEST(ClientScaleOut, ReplicaAddressesEnumerateListsAndResolvedNames) {
  using client_detail::replica_addresses;
  const auto list = replica_addresses("127.0.0.1:1,127.0.0.2:2");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].target, "ipv4:127.0.0.1:1");
  EXPECT_EQ(list[1].target, "ipv4:127.0.0.2:2");
  const auto v6 = replica_addresses("[::1]:5,[::2]:6");
  ASSERT_EQ(v6.size(), 2u);
  EXPECT_EQ(v6[1].target, "ipv6:[::2]:6");
  const auto uri = replica_addresses("ipv4:10.0.0.1:7,10.0.0.2:7");
  ASSERT_EQ(uri.size(), 2u);
  EXPECT_EQ(uri[1].target, "ipv4:10.0.0.2:7");
  // A dns: name is resolved now (localhost: the loopback address(es), deduplicated).
  for (const std::string target : {"dns:///localhost:50051", "dns://8.8.8.8/localhost:50051"}) {
    const auto resolved = replica_addresses(target);
    ASSERT_FALSE(resolved.empty()) << target;
    for (const auto& replica : resolved) {
      EXPECT_TRUE(replica.target == "ipv4:127.0.0.1:50051" || replica.target == "ipv6:[::1]:50051") << replica.target;
      EXPECT_EQ(replica.host_name, "localhost");
    }
  }
  // One server (pick_first), resolvers the client cannot enumerate, unresolvable names: none.
  EXPECT_TRUE(replica_addresses("127.0.0.1:50051").empty());
  EXPECT_TRUE(replica_addresses("localhost:50051").empty());
  EXPECT_TRUE(replica_addresses("dns:localhost:50051").empty());  // no "//": one server, pick_first
  EXPECT_TRUE(replica_addresses("unix:/tmp/frogger.sock").empty());
  EXPECT_TRUE(replica_addresses("dns:///no-such-host.invalid:1").empty());
  EXPECT_TRUE(replica_addresses("dns:///localhost").empty());
}

TEST(ClientScaleOut, BadTargetListsAreRejectedWithTheField) {
  ClientOptions options;
  options.target = "127.0.0.1:1,example.org:2";
  options.connect_timeout = std::chrono::milliseconds(100);
  try {
    Client client(options);
    FAIL() << "a host name in a replica list was accepted";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("ClientOptions.target"), std::string::npos) << e.what();
  }
  options.target = "127.0.0.1:1";
  options.max_attempts = 9;
  EXPECT_THROW(Client{options}, ClientError);
}

}  // namespace
}  // namespace frogger
