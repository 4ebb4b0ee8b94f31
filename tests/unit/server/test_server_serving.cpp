// Serving behaviour of frogger-server (issue 12): authentication in the transport, the stop
// sequence (drain with health NOT_SERVING, then shutdown; a second signal exits at once),
// per-service and overload health, google.rpc error details, and CANCELLED accounting for
// clients that go away. The real executable on 127.0.0.1 (label integration) where the
// process matters (auth, signals, a killed client); the server in-process with a test solver
// where the queue has to be held full or a solve held open.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "error_details.hpp"
#include "frogger/client/client_error.hpp"
#include "frogger/v1/frogger.grpc.pb.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "health_check.grpc.pb.h"
#include "server_process.hpp"
#include "server_test_support.hpp"

// Last: httplib.h's system headers break Eigen's templates when included before them.
#include <httplib.h>

namespace frogger::server {
namespace {

namespace v1 = frogger::v1;
using frogger::testing::ServerProcess;
using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;
using testing::EchoSolver;
using testing::TestServer;
using testing::test_config;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr const char* kToken = "s3cret-token";

// A free loopback port for the metrics endpoint (its port is not printed on stdout).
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

// GET /metrics: {HTTP status, body}; {0, ""} when nothing answered.
std::pair<int, std::string> scrape(int port, const std::string& authorization = "") {
  httplib::Client http("127.0.0.1", port);
  http.set_connection_timeout(5);
  httplib::Headers headers;
  if (!authorization.empty()) headers.emplace("Authorization", authorization);
  const auto response = http.Get("/metrics", headers);
  if (!response) return {0, ""};
  return {response->status, response->body};
}

// The value of the sample `series` (name with labels, e.g. frogger_overloaded or
// frogger_requests_total{method="Refine",code="OK"}), -1 when absent.
double sample(const std::string& text, const std::string& series) {
  const std::string key = "\n" + series + " ";
  const auto at = ("\n" + text).find(key);
  if (at == std::string::npos) return -1.0;
  return std::stod(text.substr(at + key.size() - 1));
}

struct HealthAnswer {
  grpc::StatusCode code;
  HealthCheckResponse::ServingStatus status;
};

HealthAnswer check_health(const std::shared_ptr<grpc::Channel>& channel, const std::string& service) {
  auto health = grpc::health::v1::Health::NewStub(channel);
  HealthCheckRequest request;
  request.set_service(service);
  HealthCheckResponse response;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 5s);
  const grpc::Status status = health->Check(&context, request, &response);
  return {status.error_code(), response.status()};
}

// Polls until `service`'s health is `wanted` (or `timeout` passes); the last answer.
HealthAnswer await_health(const std::shared_ptr<grpc::Channel>& channel, const std::string& service,
                          HealthCheckResponse::ServingStatus wanted, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  HealthAnswer answer = check_health(channel, service);
  while (answer.status != wanted && Clock::now() < end) {
    std::this_thread::sleep_for(20ms);
    answer = check_health(channel, service);
  }
  return answer;
}

// A unary call with raw request bytes (no client-side serialization: garbage goes as is).
grpc::Status raw_unary(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                       const std::string& bytes, const std::string& authorization) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 60s);
  if (!authorization.empty()) context.AddMetadata("authorization", authorization);
  grpc::Slice slice(bytes);
  grpc::ByteBuffer request(&slice, 1), response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&context, method, grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status status) { done.set_value(std::move(status)); });
  return done.get_future().get();
}

grpc::Status list_models(const std::shared_ptr<grpc::Channel>& channel,
                         const std::string& authorization) {
  auto stub = v1::GraspService::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 5s);
  if (!authorization.empty()) context.AddMetadata("authorization", authorization);
  v1::ListModelsResponse response;
  return stub->ListModels(&context, v1::ListModelsRequest(), &response);
}

google::rpc::Status decoded_details(const grpc::Status& status) {
  google::rpc::Status details;
  EXPECT_FALSE(status.error_details().empty()) << "no grpc-status-details-bin";
  EXPECT_TRUE(details.ParseFromString(status.error_details()));
  return details;
}

std::vector<std::string> server_args(std::vector<std::string> extra) {
  std::vector<std::string> args{"--address", "127.0.0.1:0", "--preload-builtins", "false",
                                "--threads", "2", "--log-level", "warn"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

bool has_metrics(const std::vector<std::string>& args) {
  for (const auto& arg : args) {
    if (arg == "--metrics-address") return true;
  }
  return false;
}

std::vector<std::string> with_metrics_off(std::vector<std::string> args) {
  if (!has_metrics(args)) {
    args.push_back("--metrics-address");
    args.push_back("off");
  }
  return args;
}

// -- authentication ---------------------------------------------------------------------------

TEST(ServerAuth, FieldParsingFollowsTheFieldReasonConvention) {
  const auto plain = field_violation_of("candidates[3].q: expected 22 values, got 21");
  ASSERT_TRUE(plain.has_value());
  EXPECT_EQ(plain->field, "candidates[3].q");
  EXPECT_EQ(plain->description, "expected 22 values, got 21");
  const auto quoted = field_violation_of("robot_id 'x:y': no such robot");
  ASSERT_TRUE(quoted.has_value());
  EXPECT_EQ(quoted->field, "robot_id");
  EXPECT_EQ(quoted->description, "no such robot");
  const auto noted = field_violation_of("grasps[0].q[7] (joint_3): must be finite, got nan");
  ASSERT_TRUE(noted.has_value());
  EXPECT_EQ(noted->field, "grasps[0].q[7]");
  EXPECT_EQ(noted->description, "must be finite, got nan");
  EXPECT_FALSE(field_violation_of("the work queue is full: 3 candidate(s)").has_value());
  EXPECT_FALSE(field_violation_of("candidates[x].q: bad index").has_value());
  EXPECT_FALSE(field_violation_of("no field here").has_value());
  EXPECT_FALSE(field_violation_of(": empty field").has_value());
}

TEST(ServerAuth, TokenIsCheckedWithACaseInsensitiveSchemeAndHealthStaysOpen) {
  const int metrics_port = free_port();
  ServerProcess server(server_args({"--auth-token", kToken, "--metrics-address",
                                    "127.0.0.1:" + std::to_string(metrics_port)}));
  ASSERT_FALSE(server.target().empty());
  auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  const std::string token(kToken);

  EXPECT_EQ(list_models(channel, "").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(list_models(channel, "Bearer wrong").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(list_models(channel, "Basic " + token).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(list_models(channel, "Bearer" + token).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(list_models(channel, "Bearer " + token + "x").error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  for (const std::string scheme : {"Bearer", "bearer", "BEARER", "bEaReR"}) {
    const grpc::Status status = list_models(channel, scheme + " " + token);
    EXPECT_TRUE(status.ok()) << scheme << ": " << status.error_message();
  }
  const grpc::Status refused = list_models(channel, "Bearer wrong");
  EXPECT_EQ(refused.error_message().find("wrong"), std::string::npos) << "echoes the token";

  // Health needs no token, for "" and for the service.
  for (const std::string service : {"", "frogger.v1.GraspService"}) {
    const HealthAnswer answer = check_health(channel, service);
    EXPECT_EQ(answer.code, grpc::StatusCode::OK) << service;
    EXPECT_EQ(answer.status, HealthCheckResponse::SERVING) << service;
  }

  // The handlers never saw the refused calls: only the authenticated ListModels are counted.
  const auto [code, text] = scrape(metrics_port);
  ASSERT_EQ(code, 200);
  EXPECT_EQ(sample(text, "frogger_requests_total{method=\"ListModels\",code=\"OK\"}"), 4.0);
  EXPECT_EQ(sample(text, "frogger_requests_total{method=\"ListModels\",code=\"UNAUTHENTICATED\"}"),
            -1.0);
  EXPECT_EQ(sample(text, "frogger_auth_rejections_total"), 6.0);
  EXPECT_EQ(server.terminate(20s), 0);
}

TEST(ServerAuth, LargeMessageWithoutTokenIsRefusedBeforeItIsParsed) {
  const int metrics_port = free_port();
  ServerProcess server(server_args({"--auth-token", kToken, "--metrics-address",
                                    "127.0.0.1:" + std::to_string(metrics_port), "--drain-seconds",
                                    "0"}));
  ASSERT_FALSE(server.target().empty());
  auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  // 48 MiB that are no protobuf at all (0xff is never a valid field key): whoever parses it
  // fails. Without a token the answer is UNAUTHENTICATED, so nothing parsed it; with the token
  // the same bytes reach gRPC's deserializer and fail there (INVALID_ARGUMENT naming the
  // request, ParseErrorInterceptor).
  const std::string garbage(48u << 20, '\xff');
  const std::string method = "/frogger.v1.GraspService/RegisterObject";
  const grpc::Status anonymous = raw_unary(channel, method, garbage, "");
  EXPECT_EQ(anonymous.error_code(), grpc::StatusCode::UNAUTHENTICATED) << anonymous.error_message();
  const grpc::Status wrong = raw_unary(channel, method, garbage, "Bearer nope");
  EXPECT_EQ(wrong.error_code(), grpc::StatusCode::UNAUTHENTICATED) << wrong.error_message();
  const grpc::Status authenticated = raw_unary(channel, method, garbage, std::string("Bearer ") + kToken);
  EXPECT_EQ(authenticated.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(authenticated.error_message(),
            "request: not a valid protobuf message for /frogger.v1.GraspService/RegisterObject");

  const auto [code, text] = scrape(metrics_port);
  ASSERT_EQ(code, 200);
  EXPECT_EQ(sample(text, "frogger_auth_rejections_total"), 2.0);
  EXPECT_EQ(sample(text, "frogger_unparseable_requests_total"), 1.0);
  EXPECT_EQ(text.find("method=\"RegisterObject\""), std::string::npos)
      << "a RegisterObject handler ran";
  // And the server is fine afterwards.
  EXPECT_TRUE(list_models(channel, std::string("Bearer ") + kToken).ok());
  EXPECT_EQ(server.terminate(20s), 0);
}

TEST(ServerAuth, MetricsEndpointTakesItsOwnToken) {
  const int metrics_port = free_port();
  ServerProcess server(server_args({"--metrics-token", "scrape-me", "--metrics-address",
                                    "127.0.0.1:" + std::to_string(metrics_port), "--drain-seconds",
                                    "0"}));
  ASSERT_FALSE(server.target().empty());
  EXPECT_EQ(scrape(metrics_port).first, 401);
  EXPECT_EQ(scrape(metrics_port, "Bearer wrong").first, 401);
  const auto [code, text] = scrape(metrics_port, "bearer scrape-me");
  EXPECT_EQ(code, 200);
  EXPECT_NE(text.find("frogger_queue_depth"), std::string::npos);
  EXPECT_EQ(server.terminate(20s), 0);
}

// -- health and the stop sequence -------------------------------------------------------------

TEST(ServerHealth, ReportsPerServiceStatus) {
  ServerProcess server(with_metrics_off(server_args({"--drain-seconds", "0"})));
  ASSERT_FALSE(server.target().empty());
  auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  EXPECT_EQ(check_health(channel, "").status, HealthCheckResponse::SERVING);
  EXPECT_EQ(check_health(channel, "frogger.v1.GraspService").status, HealthCheckResponse::SERVING);
  EXPECT_EQ(check_health(channel, "no.such.Service").code, grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(server.terminate(20s), 0);
}

TEST(ServerHealth, SigtermDrainsWithHealthNotServingThenExitsZero) {
  const double drain_s = 2.0;
  ServerProcess server(with_metrics_off(
      server_args({"--drain-seconds", std::to_string(drain_s), "--drain-timeout", "5"})));
  ASSERT_FALSE(server.target().empty());
  auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  ASSERT_TRUE(list_models(channel, "").ok());

  const auto signalled = Clock::now();
  server.send_signal(SIGTERM);
  for (const std::string service : {"", "frogger.v1.GraspService"}) {
    EXPECT_EQ(await_health(channel, service, HealthCheckResponse::NOT_SERVING, 1500ms).status,
              HealthCheckResponse::NOT_SERVING)
        << service;
  }
  // Still serving during the drain period.
  const grpc::Status during = list_models(channel, "");
  EXPECT_TRUE(during.ok()) << during.error_message();
  if (Clock::now() - signalled < 1500ms) {
    EXPECT_EQ(server.wait_exit(0ms), -1) << "exited before the drain period was over";
  }
  EXPECT_EQ(server.wait_exit(15s), 0);
  EXPECT_GE(std::chrono::duration<double>(Clock::now() - signalled).count(), drain_s);
}

TEST(ServerHealth, SecondSignalExitsAtOnce) {
  ServerProcess server(with_metrics_off(server_args({"--drain-seconds", "60"})));
  ASSERT_FALSE(server.target().empty());
  auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  server.send_signal(SIGTERM);
  ASSERT_EQ(await_health(channel, "", HealthCheckResponse::NOT_SERVING, 3000ms).status,
            HealthCheckResponse::NOT_SERVING);
  EXPECT_EQ(server.wait_exit(200ms), -1) << "the first signal must drain, not exit";
  server.send_signal(SIGINT);
  // Far below the 60 s drain: the second signal does not wait for it.
  EXPECT_EQ(server.wait_exit(10s), 128 + SIGINT);
}

TEST(ServerHealth, SaturatedQueueMakesTheServiceNotServingAndRecovers) {
  ServerConfig config = test_config(1);
  config.queue_limit = 4;
  auto solver = std::make_shared<EchoSolver>(400ms);
  TestServer t(config, solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  auto refine = [&](int count) {
    v1::RefineRequest request;
    request.set_robot_id(robot);
    request.set_object_id(object);
    for (int i = 0; i < count; ++i) {
      auto* q = request.add_candidates()->mutable_q();
      for (int k = 0; k < 22; ++k) q->add_values(0.0);
    }
    v1::RefineResponse response;
    grpc::ClientContext context;
    return t.stub->Refine(&context, request, &response);
  };
  auto first = std::async(std::launch::async, refine, 1);
  while (solver->calls == 0) std::this_thread::sleep_for(5ms);  // the worker is busy
  auto second = std::async(std::launch::async, refine, 4);       // 4 of 4 queued
  const HealthAnswer overloaded =
      await_health(t.channel, kGraspServiceName, HealthCheckResponse::NOT_SERVING, 3000ms);
  EXPECT_EQ(overloaded.status, HealthCheckResponse::NOT_SERVING);
  EXPECT_TRUE(t.server.overloaded() || overloaded.status == HealthCheckResponse::NOT_SERVING);
  // The process as a whole stays SERVING (liveness must not restart an overloaded server).
  EXPECT_EQ(check_health(t.channel, "").status, HealthCheckResponse::SERVING);
  EXPECT_TRUE(first.get().ok());
  EXPECT_TRUE(second.get().ok());
  EXPECT_EQ(await_health(t.channel, kGraspServiceName, HealthCheckResponse::SERVING, 3000ms).status,
            HealthCheckResponse::SERVING);
  EXPECT_FALSE(t.server.overloaded());
}

// -- error details ----------------------------------------------------------------------------

TEST(ServerErrorDetails, InvalidArgumentCarriesBadRequestWithTheField) {
  TestServer t(test_config());
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);

  v1::RefineRequest request;
  request.set_robot_id(robot);
  request.set_object_id(object);
  request.add_candidates()->mutable_q()->add_values(0.0);  // 1 value instead of 22
  v1::RefineResponse response;
  grpc::ClientContext context;
  const grpc::Status status = t.stub->Refine(&context, request, &response);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(status.error_message().rfind("candidates[0].q: ", 0), 0u) << status.error_message();

  const google::rpc::Status details = decoded_details(status);
  EXPECT_EQ(details.code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
  EXPECT_EQ(details.message(), status.error_message());
  ASSERT_EQ(details.details_size(), 1);
  google::rpc::BadRequest bad_request;
  ASSERT_TRUE(details.details(0).UnpackTo(&bad_request));
  ASSERT_EQ(bad_request.field_violations_size(), 1);
  EXPECT_EQ(bad_request.field_violations(0).field(), "candidates[0].q");
  EXPECT_EQ("candidates[0].q: " + bad_request.field_violations(0).description(),
            status.error_message());

  // The C++ client surfaces the same.
  const ClientError error("Refine", status);
  ASSERT_EQ(error.field_violations().size(), 1u);
  EXPECT_EQ(error.field_violations()[0].field, "candidates[0].q");
  EXPECT_EQ(error.server_message(), status.error_message());

  v1::RefineRequest empty;
  v1::RefineResponse empty_response;
  grpc::ClientContext context2;
  const grpc::Status missing = t.stub->Refine(&context2, empty, &empty_response);
  ASSERT_EQ(missing.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  google::rpc::BadRequest missing_field;
  ASSERT_TRUE(decoded_details(missing).details(0).UnpackTo(&missing_field));
  EXPECT_EQ(missing_field.field_violations(0).field(), "robot_id");
}

TEST(ServerErrorDetails, UnparseableRequestIsInvalidArgumentNotInternal) {
  TestServer t(test_config());
  const std::string garbage("\xff\xff\xff", 3);
  for (const std::string method : {"Refine", "ListModels", "RegisterRobot"}) {
    const grpc::Status status =
        raw_unary(t.channel, "/frogger.v1.GraspService/" + method, garbage, "");
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << method;
    google::rpc::BadRequest bad_request;
    ASSERT_TRUE(decoded_details(status).details(0).UnpackTo(&bad_request)) << method;
    EXPECT_EQ(bad_request.field_violations(0).field(), "request");
  }
  // A valid request still goes through the interceptor untouched.
  EXPECT_TRUE(list_models(t.channel, "").ok());
}

TEST(ServerErrorDetails, ResourceExhaustedCarriesRetryInfo) {
  ServerConfig config = test_config(1);
  config.queue_limit = 2;
  auto solver = std::make_shared<EchoSolver>(300ms);
  TestServer t(config, solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  auto request_of = [&](int count) {
    v1::RefineRequest request;
    request.set_robot_id(robot);
    request.set_object_id(object);
    for (int i = 0; i < count; ++i) {
      auto* q = request.add_candidates()->mutable_q();
      for (int k = 0; k < 22; ++k) q->add_values(0.0);
    }
    return request;
  };
  auto refine = [&](int count) {
    v1::RefineResponse response;
    grpc::ClientContext context;
    return t.stub->Refine(&context, request_of(count), &response);
  };
  // Full for now: the worker holds one of two candidates, one is queued, two more do not fit.
  auto first = std::async(std::launch::async, refine, 2);
  while (solver->calls == 0) std::this_thread::sleep_for(5ms);
  const grpc::Status status = refine(2);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(status.error_message().find("the work queue is full"), std::string::npos);
  const google::rpc::Status details = decoded_details(status);
  ASSERT_EQ(details.details_size(), 1);
  google::rpc::RetryInfo retry;
  ASSERT_TRUE(details.details(0).UnpackTo(&retry));
  EXPECT_EQ(retry.retry_delay().seconds() * 1000 + retry.retry_delay().nanos() / 1'000'000,
            kRetryDelay.count());
  const ClientError error("Refine", status);
  ASSERT_TRUE(error.retry_delay().has_value());
  EXPECT_EQ(*error.retry_delay(), kRetryDelay);
  EXPECT_TRUE(error.field_violations().empty());

  // Never fits a queue of 2: no RetryInfo (a client splits such a batch instead of retrying).
  const grpc::Status never = refine(3);
  ASSERT_EQ(never.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(never.error_message().find("3 candidates can never fit the work queue (at most 2"),
            std::string::npos)
      << never.error_message();
  EXPECT_FALSE(ClientError("Refine", never).retry_delay().has_value());
  EXPECT_TRUE(first.get().ok());
}

// -- a client that goes away ------------------------------------------------------------------

TEST(ServerCancellation, CancelledStreamsAndGeneratesAreCountedCancelled) {
  ServerConfig config = test_config(2);
  auto solver = std::make_shared<EchoSolver>(3000ms);
  TestServer t(config, solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  {
    grpc::ClientContext context;
    auto stream = t.stub->RefineStream(&context);
    v1::RefineStreamRequest setup;
    setup.mutable_setup()->set_robot_id(robot);
    setup.mutable_setup()->set_object_id(object);
    ASSERT_TRUE(stream->Write(setup));
    v1::RefineStreamRequest candidate;
    for (int k = 0; k < 22; ++k) candidate.mutable_candidate()->mutable_q()->add_values(0.0);
    ASSERT_TRUE(stream->Write(candidate));
    while (solver->running == 0) std::this_thread::sleep_for(5ms);
    context.TryCancel();
    stream->Finish();
  }
  // The stream's solve winds down first, so that the wait below sees Generate's own trial
  // (otherwise Generate could be cancelled before its handler started and never be counted).
  while (solver->running != 0) std::this_thread::sleep_for(5ms);
  {
    v1::GenerateRequest request;
    request.set_robot_id(robot);
    request.set_object_id(object);
    request.set_num_grasps(10);
    grpc::ClientContext context;
    auto reader = t.stub->Generate(&context, request);
    while (solver->running == 0) std::this_thread::sleep_for(5ms);
    context.TryCancel();
    reader->Finish();
  }
  const auto end = Clock::now() + 10s;
  const auto& metrics = t.server.metrics();
  while ((metrics.request_count("RefineStream", "CANCELLED") +
              metrics.request_count("Generate", "CANCELLED") <
          2) &&
         Clock::now() < end) {
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(metrics.request_count("RefineStream", "CANCELLED"), 1u);
  EXPECT_EQ(metrics.request_count("Generate", "CANCELLED"), 1u);
  EXPECT_EQ(metrics.request_count("RefineStream", "UNAVAILABLE"), 0u);
  EXPECT_EQ(metrics.request_count("Generate", "UNAVAILABLE"), 0u);
}

TEST(ServerCancellation, ExpiredDeadlineIsCountedDeadlineExceededNotCancelled) {
  auto solver = std::make_shared<EchoSolver>(2000ms);
  TestServer t(test_config(1), solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  v1::RefineRequest request;
  request.set_robot_id(robot);
  request.set_object_id(object);
  auto* q = request.add_candidates()->mutable_q();
  for (int k = 0; k < 22; ++k) q->add_values(0.0);
  // The only worker is busy for 2 s, so the second call waits in the queue past its deadline.
  auto busy = std::async(std::launch::async, [&] {
    v1::RefineResponse response;
    grpc::ClientContext context;
    return t.stub->Refine(&context, request, &response);
  });
  while (solver->running == 0) std::this_thread::sleep_for(5ms);
  v1::RefineResponse response;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 200ms);
  EXPECT_EQ(t.stub->Refine(&context, request, &response).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_TRUE(busy.get().ok());
  const auto& metrics = t.server.metrics();
  const auto end = Clock::now() + 10s;
  while (metrics.request_count("Refine", "DEADLINE_EXCEEDED") +
                 metrics.request_count("Refine", "CANCELLED") ==
             0 &&
         Clock::now() < end) {
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(metrics.request_count("Refine", "DEADLINE_EXCEEDED"), 1u);
  EXPECT_EQ(metrics.request_count("Refine", "CANCELLED"), 0u);
}

// A client process SIGKILLed mid-stream (its connection dies without a word).
TEST(ServerCancellation, KilledClientIsCountedCancelled) {
  const int metrics_port = free_port();
  ServerProcess server(server_args({"--metrics-address", "127.0.0.1:" + std::to_string(metrics_port),
                                    "--drain-seconds", "0"}));
  ASSERT_FALSE(server.target().empty());
  auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  auto stub = v1::GraspService::NewStub(channel);
  v1::RegisterRobotRequest robot_request;
  robot_request.set_urdf(testing::read_asset("robots/allegro_rh/allegro_rh.urdf"));
  robot_request.set_hand_spec(testing::read_asset("robots/allegro_rh/allegro_rh.hand.json"));
  v1::RegisterRobotResponse robot;
  grpc::ClientContext c1;
  ASSERT_TRUE(stub->RegisterRobot(&c1, robot_request, &robot).ok());
  v1::RegisterObjectRequest object_request;
  object_request.mutable_primitive()->mutable_sphere()->set_radius(0.05);
  v1::RegisterObjectResponse object;
  grpc::ClientContext c2;
  ASSERT_TRUE(stub->RegisterObject(&c2, object_request, &object).ok());

  auto hex = [](const std::string& bytes) {
    std::string text;
    char digits[3];
    for (unsigned char c : bytes) {
      std::snprintf(digits, sizeof digits, "%02x", c);
      text += digits;
    }
    return text;
  };
  v1::RefineStreamRequest setup;
  setup.mutable_setup()->set_robot_id(robot.robot_id());
  setup.mutable_setup()->set_object_id(object.object_id());
  v1::RefineStreamRequest candidate;
  for (int k = 0; k < 22; ++k) candidate.mutable_candidate()->mutable_q()->add_values(0.0);

  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const std::string setup_hex = hex(setup.SerializeAsString());
  const std::string candidate_hex = hex(candidate.SerializeAsString());
  const pid_t client = fork();
  if (client == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    execl("/usr/bin/python3", "python3", FROGGER_STREAM_AND_HANG, server.target().c_str(),
          setup_hex.c_str(), candidate_hex.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  FILE* from_client = fdopen(out[0], "r");
  char line[64] = {};
  ASSERT_NE(std::fgets(line, sizeof line, from_client), nullptr) << "the client did not start";
  EXPECT_EQ(std::string(line), "sent\n");
  std::fclose(from_client);
  std::this_thread::sleep_for(300ms);  // let the server read both messages
  kill(client, SIGKILL);
  waitpid(client, nullptr, 0);

  const std::string cancelled = "frogger_requests_total{method=\"RefineStream\",code=\"CANCELLED\"}";
  const auto end = Clock::now() + 10s;
  std::string text = scrape(metrics_port).second;
  while (sample(text, cancelled) < 1.0 && Clock::now() < end) {
    std::this_thread::sleep_for(50ms);
    text = scrape(metrics_port).second;
  }
  EXPECT_EQ(sample(text, cancelled), 1.0) << text;
  EXPECT_EQ(sample(text, "frogger_requests_total{method=\"RefineStream\",code=\"UNAVAILABLE\"}"),
            -1.0);
  EXPECT_EQ(server.terminate(20s), 0);
}

}  // namespace
}  // namespace frogger::server
