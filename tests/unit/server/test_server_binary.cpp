// The real frogger-server executable: starts on an ephemeral loopback port (read from its
// stdout), answers health checks, reflection and RPCs, and exits 0 after SIGTERM. Label: integration.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <set>
#include <cstdio>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>
#include <sys/wait.h>
#include <unistd.h>

#include "frogger/v1/frogger.grpc.pb.h"
#include "health_check.grpc.pb.h"
#include "reflection_subset.grpc.pb.h"

namespace {

struct ServerProcess {
  pid_t pid = -1;
  std::string target;  // HOST:PORT from the "listening on" line
};

// Starts frogger-server with `args` and waits for its "listening on" line.
ServerProcess start_server(const std::vector<std::string>& args) {
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error("pipe failed");
  ServerProcess process;
  process.pid = fork();
  if (process.pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(FROGGER_SERVER_BINARY));
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    execv(FROGGER_SERVER_BINARY, argv.data());
    _exit(127);
  }
  close(out[1]);
  FILE* stream = fdopen(out[0], "r");
  char line[512];
  const std::string marker = "listening on ";
  while (std::fgets(line, sizeof line, stream) != nullptr) {
    const std::string text(line);
    if (const auto at = text.find(marker); at != std::string::npos) {
      process.target = text.substr(at + marker.size());
      while (!process.target.empty() && std::isspace(static_cast<unsigned char>(process.target.back()))) {
        process.target.pop_back();
      }
      break;
    }
  }
  std::fclose(stream);
  return process;
}

int wait_for_exit(pid_t pid, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

TEST(ServerBinary, ServesOnAnEphemeralPortAndExitsZeroOnSigterm) {
  ServerProcess server = start_server({"--address", "127.0.0.1:0", "--metrics-address", "off",
                                       "--preload-builtins", "false", "--threads", "2",
                                       "--log-level", "warn"});
  ASSERT_GT(server.pid, 0);
  ASSERT_FALSE(server.target.empty()) << "no 'listening on' line";
  EXPECT_EQ(server.target.rfind("127.0.0.1:", 0), 0u) << server.target;

  auto channel = grpc::CreateChannel(server.target, grpc::InsecureChannelCredentials());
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
  ASSERT_EQ(kill(server.pid, SIGTERM), 0);
  EXPECT_EQ(wait_for_exit(server.pid, std::chrono::seconds(20)), 0);
}

TEST(ServerBinary, HelpExitsZeroAndBadOptionsDoNot) {
  for (const auto& [args, expected_zero] :
       std::vector<std::pair<std::vector<std::string>, bool>>{{{"--help"}, true},
                                                              {{"--threads", "0"}, false}}) {
    const pid_t pid = fork();
    if (pid == 0) {
      std::vector<char*> argv{const_cast<char*>(FROGGER_SERVER_BINARY)};
      for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
      argv.push_back(nullptr);
      freopen("/dev/null", "w", stdout);
      freopen("/dev/null", "w", stderr);
      execv(FROGGER_SERVER_BINARY, argv.data());
      _exit(127);
    }
    const int code = wait_for_exit(pid, std::chrono::seconds(10));
    EXPECT_EQ(code == 0, expected_zero) << args.front() << " exited " << code;
  }
}

}  // namespace
