// The real frogger-server executable: starts on an ephemeral loopback port (read from its
// stdout), answers health checks, reflection and RPCs, and exits 0 after SIGTERM. Label: integration.
#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>

#include <grpcpp/grpcpp.h>

#include "frogger/v1/frogger.grpc.pb.h"
#include "health_check.grpc.pb.h"
#include "reflection_subset.grpc.pb.h"
#include "server_process.hpp"

namespace {

using frogger::testing::ServerProcess;

TEST(ServerBinary, ServesOnAnEphemeralPortAndExitsZeroOnSigterm) {
  ServerProcess server({"--address", "127.0.0.1:0", "--metrics-address", "off", "--preload-builtins", "false",
                        "--threads", "2", "--log-level", "warn"});
  ASSERT_GT(server.pid(), 0);
  ASSERT_FALSE(server.target().empty()) << "no 'listening on' line";
  EXPECT_EQ(server.target().rfind("127.0.0.1:", 0), 0u) << server.target();

  auto channel = grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
  auto health = grpc::health::v1::Health::NewStub(channel);
  grpc::health::v1::HealthCheckResponse health_response;
  grpc::ClientContext c1;
  c1.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  ASSERT_TRUE(health->Check(&c1, grpc::health::v1::HealthCheckRequest(), &health_response).ok());
  EXPECT_EQ(health_response.status(), grpc::health::v1::HealthCheckResponse::SERVING);

  auto stub = frogger::v1::GraspService::NewStub(channel);
  frogger::v1::GetRobotRequest request;
  request.set_robot_id("unknown");
  frogger::v1::RobotInfo info;
  grpc::ClientContext c2;
  EXPECT_EQ(stub->GetRobot(&c2, request, &info).error_code(), grpc::StatusCode::NOT_FOUND);

  // Reflection lists the service (grpcurl and friends rely on it).
  {
  auto reflection = grpc::reflection::v1alpha::ServerReflection::NewStub(channel);
  grpc::ClientContext c3;
  auto stream = reflection->ServerReflectionInfo(&c3);
  grpc::reflection::v1alpha::ServerReflectionRequest list_request;
  list_request.set_list_services("");
  ASSERT_TRUE(stream->Write(list_request));
  stream->WritesDone();
  grpc::reflection::v1alpha::ServerReflectionResponse list_response;
  ASSERT_TRUE(stream->Read(&list_response));
  std::set<std::string> services;
  for (const auto& service : list_response.list_services_response().service()) {
    services.insert(service.name());
  }
  EXPECT_TRUE(services.count("frogger.v1.GraspService")) << services.size();
  EXPECT_TRUE(stream->Finish().ok());

  }
  EXPECT_EQ(server.terminate(std::chrono::seconds(20)), 0);
}

TEST(ServerBinary, HelpExitsZeroAndBadOptionsDoNot) {
  for (const auto& [args, expected_zero] :
       std::vector<std::pair<std::vector<std::string>, bool>>{{{"--help"}, true},
                                                              {{"--threads", "0"}, false}}) {
    // Both exit without listening: the constructor reads to the end of their output, and
    // terminate() collects the exit status.
    ServerProcess server(args);
    EXPECT_TRUE(server.target().empty());
    const int code = server.terminate(std::chrono::seconds(10));
    EXPECT_EQ(code == 0, expected_zero) << args.front() << " exited " << code;
  }
}

}  // namespace
