// The Render RPC on the real frogger-server through frogger::Client (label integration): with
// engine/sim's offscreen renderer in the build (FROGGER_WITH_RENDER) a grasp comes back as a
// PNG of the requested size, the same request gives the same bytes and another grasp other
// ones; without it the answer is UNIMPLEMENTED saying why. On both builds bad sizes, a missing
// or malformed grasp and unknown models are refused naming the field, before any work.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "frogger/client/client.hpp"
#include "server_process.hpp"

namespace frogger {
namespace {

using frogger::testing::ServerProcess;

#ifdef FROGGER_WITH_RENDER
constexpr bool kCanRender = true;
#else
constexpr bool kCanRender = false;
#endif

std::uint32_t big_endian_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<unsigned char>(bytes.at(at + i));
  return value;
}

class ServerRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess({"--address", "127.0.0.1:0", "--metrics-address", "off", "--threads", "2",
                                 "--log-level", "error", "--drain-timeout", "10"});
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->terminate(std::chrono::seconds(20)), 0);
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override { ASSERT_FALSE(server_->target().empty()) << "frogger-server did not start"; }
  static ClientOptions options() {
    ClientOptions o;
    o.target = server_->target();
    o.connect_timeout = std::chrono::milliseconds(10000);
    o.call_timeout = std::chrono::milliseconds(60000);
    return o;
  }
  // allegro_rh at its nominal configuration beside the analytic sphere.
  static v1::RenderRequest request(Client& client) {
    const v1::RobotInfo robot = client.get_robot("allegro_rh");
    v1::RenderRequest r;
    r.set_robot_id("allegro_rh");
    r.set_object_id("analytic_sphere");
    r.mutable_grasp()->mutable_q()->mutable_values()->Assign(robot.nominal_q().begin(), robot.nominal_q().end());
    return r;
  }
  static ClientError refused(Client& client, const v1::RenderRequest& r) {
    try {
      client.render(r);
    } catch (const ClientError& error) {
      return error;
    }
    ADD_FAILURE() << "Render succeeded";
    return ClientError("Render", grpc::Status::OK);
  }

  static inline ServerProcess* server_ = nullptr;
};

TEST_F(ServerRender, DrawsAPngOfTheRequestedSizeOrSaysWhyNot) {
  Client client(options());
  v1::RenderRequest r = request(client);
  r.set_view_width(64);
  r.set_view_height(48);
  r.set_columns(4);
  if (!kCanRender) {
    const ClientError error = refused(client, r);
    EXPECT_EQ(error.code(), grpc::StatusCode::UNIMPLEMENTED);
    EXPECT_NE(error.server_message().find("OSMesa"), std::string::npos) << error.what();
    return;
  }
  const v1::RenderResponse picture = client.render(r);
  const std::string& png = picture.png();
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  // Four views of 64 × 48 in one row.
  EXPECT_EQ(big_endian_u32(png, 16), 256u);
  EXPECT_EQ(big_endian_u32(png, 20), 48u);
  EXPECT_EQ(picture.width(), 256u);
  EXPECT_EQ(picture.height(), 48u);
  // The evaluation of the grasp drawn, as Evaluate gives it: one contact per fingertip.
  EXPECT_EQ(picture.grasp().contacts_size(), 4);
  EXPECT_EQ(client.render(r).png(), png) << "the same request drew another picture";

  // Another grasp (the hand 5 cm further along x) is another picture. (The default size, 2 × 2
  // views of 480 × 360, is checked by the Python client's test.)
  r.mutable_grasp()->mutable_q()->set_values(0, r.grasp().q().values(0) + 0.05);
  EXPECT_NE(client.render(r).png(), png);
}

TEST_F(ServerRender, BadInputIsRefusedNamingTheFieldOnEveryBuild) {
  Client client(options());
  const v1::RenderRequest good = request(client);
  const auto expect_invalid = [&](const v1::RenderRequest& r, const std::string& field) {
    const ClientError error = refused(client, r);
    EXPECT_EQ(error.code(), grpc::StatusCode::INVALID_ARGUMENT) << error.what();
    EXPECT_NE(error.server_message().find(field), std::string::npos) << error.what();
  };
  v1::RenderRequest r = good;
  r.set_view_width(5000);  // beyond 1024: a hostile size
  expect_invalid(r, "view_width");
  r = good;
  r.set_view_height(8);
  expect_invalid(r, "view_height");
  r = good;
  r.set_columns(0);
  expect_invalid(r, "columns");
  r = good;
  r.clear_grasp();
  expect_invalid(r, "grasp");
  r = good;
  r.mutable_grasp()->mutable_q()->mutable_values()->RemoveLast();
  expect_invalid(r, "grasp.q");
  r = good;
  r.mutable_grasp()->mutable_q()->set_values(7, std::numeric_limits<double>::quiet_NaN());
  expect_invalid(r, "grasp.q");
  r = good;
  r.set_object_id("sha256:" + std::string(64, '0'));
  EXPECT_EQ(refused(client, r).code(), grpc::StatusCode::NOT_FOUND);
  // The server still serves.
  EXPECT_TRUE(client.healthy());
}

// --max-renders (default 1): pictures are drawn one at a time, so a render that finds another
// in flight is refused at once with a retry delay instead of holding a worker; once the first is
// done the next one is drawn.
TEST_F(ServerRender, RendersBeyondTheLimitAreRefusedWithARetryDelay) {
  Client client(options());
  v1::RenderRequest r = request(client);
  r.set_view_width(320);
  r.set_view_height(240);
  if (!kCanRender) {
    EXPECT_EQ(refused(client, r).code(), grpc::StatusCode::UNIMPLEMENTED);  // before any limit
    return;
  }
  // Three clients render at once until each has its picture; a refused one waits the delay the
  // server asked for, as a client should. With one permit, all but one of the first three are
  // refused (they arrive within milliseconds of each other; a picture takes a few hundred).
  std::mutex mutex;
  int drawn = 0;
  std::vector<std::string> refusals;
  std::vector<std::string> other_errors;
  std::vector<std::thread> clients;
  for (int c = 0; c < 3; ++c) {
    clients.emplace_back([&] {
      Client own(options());
      for (int attempt = 0; attempt < 40; ++attempt) {
        try {
          own.render(r);
          const std::lock_guard<std::mutex> lock(mutex);
          ++drawn;
          return;
        } catch (const ClientError& error) {
          const std::lock_guard<std::mutex> lock(mutex);
          if (error.code() != grpc::StatusCode::RESOURCE_EXHAUSTED || !error.retry_delay()) {
            other_errors.push_back(error.what());
            return;
          }
          refusals.push_back(error.server_message());
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });
  }
  for (std::thread& thread : clients) thread.join();
  EXPECT_TRUE(other_errors.empty()) << other_errors.front();
  EXPECT_EQ(drawn, 3) << "a refused render never got its turn";
  ASSERT_FALSE(refusals.empty()) << "three renders at once were all drawn: the limit did not apply";
  EXPECT_NE(refusals.front().find("--max-renders 1"), std::string::npos) << refusals.front();
  // Every permit was given back: a render alone is drawn at once.
  EXPECT_GT(client.render(r).png().size(), 33u);
}

// The client's health probe (health_wire.proto) speaks grpc.health.v1: the service name reaches
// the server (an unknown one is NOT_FOUND, not the process's SERVING) and the status comes back.
TEST_F(ServerRender, HealthProbeNamesTheService) {
  Client client(options());
  EXPECT_TRUE(client.healthy());
  EXPECT_TRUE(client.healthy("frogger.v1.GraspService"));
  try {
    client.healthy("no.such.Service");
    ADD_FAILURE() << "an unknown service was reported";
  } catch (const ClientError& error) {
    EXPECT_EQ(error.code(), grpc::StatusCode::NOT_FOUND) << error.what();
  }
}

}  // namespace
}  // namespace frogger
