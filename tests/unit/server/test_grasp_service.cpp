// The frogger.v1 service over a real loopback channel, in-process: registration, queries, auth,
// health, validation, batching, queue limit, cancellation and streaming.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <set>
#include <thread>
#include <vector>

#include "health_check.grpc.pb.h"
#include "server_test_support.hpp"

// Last: httplib.h's system headers break Eigen's templates when included before them.
#include <httplib.h>

namespace frogger::server {
namespace {

namespace v1 = frogger::v1;
using testing::EchoSolver;
using testing::TestServer;
using testing::test_config;
using Clock = std::chrono::steady_clock;

v1::Candidate q_candidate(int nq, double offset) {
  v1::Candidate candidate;
  for (int i = 0; i < nq; ++i) candidate.mutable_q()->add_values(i < 6 ? 0.0 : offset + 0.001 * i);
  return candidate;
}

TEST(GraspService, RegisteringTheSameRobotTwiceReturnsTheSameIdAndBuildsOnce) {
  TestServer t(test_config());
  v1::RegisterRobotRequest request;
  request.set_urdf(testing::read_asset("robots/allegro_rh/allegro_rh.urdf"));
  request.set_hand_spec(testing::read_asset("robots/allegro_rh/allegro_rh.hand.json"));
  v1::RegisterRobotResponse first, second;
  grpc::ClientContext c1, c2;
  ASSERT_TRUE(t.stub->RegisterRobot(&c1, request, &first).ok());
  ASSERT_TRUE(t.stub->RegisterRobot(&c2, request, &second).ok());
  EXPECT_EQ(first.robot_id(), second.robot_id());
  EXPECT_EQ(first.robot_id().rfind("sha256:", 0), 0u);
  EXPECT_FALSE(first.already_registered());
  EXPECT_TRUE(second.already_registered());
  EXPECT_EQ(first.robot().coordinate_names_size(), 22);
  EXPECT_EQ(first.robot().coordinate_names(0), "base_x");
  EXPECT_EQ(first.robot().fingertips_size(), 4);
  EXPECT_TRUE(first.robot().floating_base());

  v1::GetRobotRequest get;
  get.set_robot_id(first.robot_id());
  v1::RobotInfo info;
  grpc::ClientContext c3;
  ASSERT_TRUE(t.stub->GetRobot(&c3, get, &info).ok());
  EXPECT_EQ(info.coordinate_names_size(), 22);
}

TEST(GraspService, ConcurrentRegistrationsOfOneRobotBuildItOnce) {
  TestServer t(test_config());
  std::vector<std::thread> threads;
  std::vector<v1::RegisterRobotResponse> responses(6);
  v1::RegisterRobotRequest request;
  request.set_urdf(testing::read_asset("robots/allegro_rh/allegro_rh.urdf"));
  request.set_hand_spec(testing::read_asset("robots/allegro_rh/allegro_rh.hand.json"));
  for (auto& response : responses) {
    threads.emplace_back([&] {
      grpc::ClientContext context;
      EXPECT_TRUE(t.stub->RegisterRobot(&context, request, &response).ok());
    });
  }
  for (auto& thread : threads) thread.join();
  int built = 0;
  for (const auto& response : responses) {
    EXPECT_EQ(response.robot_id(), responses[0].robot_id());
    built += response.already_registered() ? 0 : 1;
  }
  EXPECT_EQ(built, 1);
}

TEST(GraspService, PrimitiveObjectsAreContentAddressedAndReported) {
  TestServer t(test_config());
  v1::RegisterObjectRequest request;
  request.mutable_primitive()->mutable_sphere()->set_radius(0.05);
  v1::RegisterObjectResponse first, second, other;
  grpc::ClientContext c1, c2, c3;
  ASSERT_TRUE(t.stub->RegisterObject(&c1, request, &first).ok());
  ASSERT_TRUE(t.stub->RegisterObject(&c2, request, &second).ok());
  EXPECT_EQ(first.object_id(), second.object_id());
  EXPECT_TRUE(second.already_registered());
  request.mutable_primitive()->mutable_sphere()->set_radius(0.06);
  ASSERT_TRUE(t.stub->RegisterObject(&c3, request, &other).ok());
  EXPECT_NE(other.object_id(), first.object_id());

  const v1::ObjectReport& report = first.object().report();
  EXPECT_TRUE(report.watertight());
  EXPECT_NEAR(report.volume(), 4.0 / 3.0 * std::numbers::pi * 0.05 * 0.05 * 0.05, 1e-9);
  EXPECT_NEAR(report.aabb_max().x(), 0.05, 1e-9);
  EXPECT_NEAR(report.aabb_min().z(), -0.05, 1e-9);
  EXPECT_GT(first.object().memory_bytes(), 0u);

  v1::ListModelsResponse listing;
  grpc::ClientContext c4;
  ASSERT_TRUE(t.stub->ListModels(&c4, v1::ListModelsRequest(), &listing).ok());
  EXPECT_EQ(listing.objects_size(), 2);
}

// A sampled sphere (golden-spiral points, deterministic) as a point-cloud source.
v1::RegisterObjectRequest sphere_cloud_request(double radius, int n) {
  v1::RegisterObjectRequest request;
  v1::PointCloudSource* cloud = request.mutable_point_cloud();
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    cloud->add_points(radius * r * std::cos(golden * i));
    cloud->add_points(radius * r * std::sin(golden * i));
    cloud->add_points(radius * z);
  }
  cloud->mutable_options()->set_grid_resolution(32);
  return request;
}

TEST(GraspService, PointCloudObjectsAreContentAddressedAndReported) {
  TestServer t(test_config());
  const v1::RegisterObjectRequest request = sphere_cloud_request(0.04, 3000);
  v1::RegisterObjectResponse first, second, other;
  grpc::ClientContext c1, c2, c3;
  const grpc::Status status = t.stub->RegisterObject(&c1, request, &first);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_TRUE(t.stub->RegisterObject(&c2, request, &second).ok());
  EXPECT_EQ(first.object_id(), second.object_id());
  EXPECT_FALSE(first.already_registered());
  EXPECT_TRUE(second.already_registered());
  EXPECT_EQ(first.object().name(), "point_cloud");
  const v1::ObjectReport& report = first.object().report();
  EXPECT_TRUE(report.watertight());
  ASSERT_TRUE(report.has_point_cloud());
  EXPECT_EQ(report.point_cloud().input_points(), 3000u);
  EXPECT_EQ(report.point_cloud().points_used() + report.point_cloud().outliers_removed(), 3000u);
  EXPECT_TRUE(report.point_cloud().normals_estimated());
  EXPECT_NEAR(report.point_cloud().grid_cell(), 0.08 / 32, 2e-4);
  EXPECT_LT(report.point_cloud().distance_p95(), 0.5 * report.point_cloud().grid_cell());
  const double volume = 4.0 / 3.0 * std::numbers::pi * 0.04 * 0.04 * 0.04;
  EXPECT_NEAR(report.volume(), volume, 0.05 * volume);
  EXPECT_NEAR(report.aabb_max().z(), 0.04, 1.5e-3);
  // Another resolution is another object.
  v1::RegisterObjectRequest finer = request;
  finer.mutable_point_cloud()->mutable_options()->set_grid_resolution(40);
  ASSERT_TRUE(t.stub->RegisterObject(&c3, finer, &other).ok());
  EXPECT_NE(other.object_id(), first.object_id());
}

TEST(GraspService, DepthObjectsAreRegisteredFromTheirViews) {
  TestServer t(test_config());
  // A fronto-parallel camera 0.3 m above a sphere of 4 cm centred at the origin, looking down.
  v1::RegisterObjectRequest request;
  v1::DepthView* view = request.mutable_depth()->add_views();
  const int side = 96;
  view->set_width(side);
  view->set_height(side);
  view->set_fx(300.0);
  view->set_fy(300.0);
  view->set_cx(47.5);
  view->set_cy(47.5);
  // X_WC: camera at z = 0.3 with its z axis along -z_W (a rotation of pi about x).
  view->mutable_camera_pose()->mutable_position()->set_z(0.3);
  view->mutable_camera_pose()->mutable_orientation()->set_x(1.0);
  view->mutable_camera_pose()->mutable_orientation()->set_w(0.0);
  for (int v = 0; v < side; ++v) {
    for (int u = 0; u < side; ++u) {
      // Ray in C: ((u - cx) / fx, (v - cy) / fy, 1); camera at distance 0.3 from the centre.
      const double a = (u - 47.5) / 300.0, b = (v - 47.5) / 300.0;
      const double norm2 = a * a + b * b + 1.0;
      // |t d - c_C|^2 = r^2 with c_C = (0, 0, 0.3) and d = (a, b, 1): solve for z = t.
      const double disc = 0.09 - norm2 * (0.09 - 0.0016);
      view->add_depth(disc < 0.0 ? 0.0f : static_cast<float>((0.3 - std::sqrt(disc)) / norm2));
    }
  }
  request.mutable_depth()->mutable_options()->set_grid_resolution(32);
  v1::RegisterObjectResponse first, second;
  grpc::ClientContext c1, c2;
  const grpc::Status status = t.stub->RegisterObject(&c1, request, &first);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_TRUE(t.stub->RegisterObject(&c2, request, &second).ok());
  EXPECT_EQ(first.object_id(), second.object_id());
  EXPECT_TRUE(second.already_registered());
  EXPECT_EQ(first.object().name(), "depth");
  const v1::ObjectReport& report = first.object().report();
  EXPECT_TRUE(report.watertight());
  EXPECT_EQ(report.point_cloud().viewpoints(), 1u);
  EXPECT_NEAR(report.aabb_max().z(), 0.04, 1.5e-3);  // the seen top of the sphere
  bool single_view = false;
  for (const std::string& w : report.warnings()) single_view |= w.find("single view") != std::string::npos;
  EXPECT_TRUE(single_view);
}

TEST(GraspService, BadPointCloudsAndDepthImagesAreInvalidArgumentNamingTheField) {
  TestServer t(test_config());
  auto expect_invalid = [&](const v1::RegisterObjectRequest& request, const std::string& needle) {
    v1::RegisterObjectResponse response;
    grpc::ClientContext context;
    const grpc::Status status = t.stub->RegisterObject(&context, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << needle;
    EXPECT_NE(status.error_message().find(needle), std::string::npos) << status.error_message();
  };
  v1::RegisterObjectRequest ragged = sphere_cloud_request(0.04, 200);
  ragged.mutable_point_cloud()->add_points(0.1);
  expect_invalid(ragged, "point_cloud.points: expected 3 values");
  v1::RegisterObjectRequest nan = sphere_cloud_request(0.04, 200);
  nan.mutable_point_cloud()->set_points(31, std::nan(""));
  expect_invalid(nan, "points[10] is not finite");
  expect_invalid(sphere_cloud_request(0.04, 20), "fewer than the 100");
  v1::RegisterObjectRequest empty;
  empty.mutable_point_cloud();
  expect_invalid(empty, "points is empty");
  v1::RegisterObjectRequest resolution = sphere_cloud_request(0.04, 200);
  resolution.mutable_point_cloud()->mutable_options()->set_grid_resolution(100000);
  expect_invalid(resolution, "point_cloud.options.grid_resolution");
  v1::RegisterObjectRequest index = sphere_cloud_request(0.04, 200);
  index.mutable_point_cloud()->add_view_of_point(3);
  expect_invalid(index, "point_cloud.view_of_point[0] = 3 names no viewpoint");
  v1::RegisterObjectRequest no_views;
  no_views.mutable_depth();
  expect_invalid(no_views, "depth.views");
  v1::RegisterObjectRequest no_pose;
  v1::DepthView* view = no_pose.mutable_depth()->add_views();
  view->set_width(2);
  view->set_height(2);
  view->set_fx(100);
  view->set_fy(100);
  for (int i = 0; i < 4; ++i) view->add_depth(0.5f);
  expect_invalid(no_pose, "depth.views[0].camera_pose");
  v1::RegisterObjectRequest negative = no_pose;
  negative.mutable_depth()->mutable_views(0)->mutable_camera_pose();
  negative.mutable_depth()->mutable_views(0)->set_depth(2, -1.0f);
  expect_invalid(negative, "views[0].depth[2]");
  // Still serving.
  EXPECT_FALSE(t.register_sphere(0.03).empty());
}

TEST(GraspService, GarbageMeshIsInvalidArgumentAndTheServerKeepsAnswering) {
  TestServer t(test_config());
  const std::string sphere_before = t.register_sphere(0.03);
  v1::RegisterObjectRequest garbage;
  garbage.mutable_mesh()->set_data(std::string("\x01\x02 definitely not a mesh \xff", 27));
  garbage.mutable_mesh()->set_format("stl");
  v1::RegisterObjectResponse response;
  grpc::ClientContext context;
  const grpc::Status status = t.stub->RegisterObject(&context, garbage, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_FALSE(status.error_message().empty());
  // The failed build is not cached, and the server goes on serving.
  EXPECT_EQ(t.register_sphere(0.03), sphere_before);
  EXPECT_FALSE(t.register_sphere(0.04).empty());
}

TEST(GraspService, UnknownIdsAreNotFound) {
  TestServer t(test_config());
  grpc::ClientContext c1, c2, c3;
  v1::GetRobotRequest robot;
  robot.set_robot_id("sha256:0000");
  v1::RobotInfo robot_info;
  EXPECT_EQ(t.stub->GetRobot(&c1, robot, &robot_info).error_code(), grpc::StatusCode::NOT_FOUND);
  v1::GetObjectRequest object;
  object.set_object_id("nope");
  v1::ObjectInfo object_info;
  EXPECT_EQ(t.stub->GetObject(&c2, object, &object_info).error_code(), grpc::StatusCode::NOT_FOUND);
  v1::RefineRequest refine;
  refine.set_robot_id("allegro_rh");  // not preloaded in this test server
  refine.set_object_id("nope");
  v1::RefineResponse refine_response;
  const grpc::Status status = t.stub->Refine(&c3, refine, &refine_response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(status.error_message().find("robot_id"), std::string::npos);
}

TEST(GraspService, BearerTokenIsRequiredOnEveryCall) {
  ServerConfig config = test_config();
  config.auth_token = "s3cret";
  TestServer t(config);
  v1::ListModelsResponse response;
  grpc::ClientContext none, wrong, right;
  EXPECT_EQ(t.stub->ListModels(&none, v1::ListModelsRequest(), &response).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  wrong.AddMetadata("authorization", "Bearer guess");
  EXPECT_EQ(t.stub->ListModels(&wrong, v1::ListModelsRequest(), &response).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  right.AddMetadata("authorization", "Bearer s3cret");
  EXPECT_TRUE(t.stub->ListModels(&right, v1::ListModelsRequest(), &response).ok());
  v1::RegisterObjectRequest object;
  object.mutable_primitive()->mutable_sphere()->set_radius(0.05);
  v1::RegisterObjectResponse object_response;
  grpc::ClientContext unauthenticated;
  EXPECT_EQ(t.stub->RegisterObject(&unauthenticated, object, &object_response).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
}

TEST(GraspService, HealthIsServing) {
  TestServer t(test_config());
  auto health = grpc::health::v1::Health::NewStub(t.channel);
  grpc::health::v1::HealthCheckResponse health_response;
  grpc::ClientContext c1;
  ASSERT_TRUE(health->Check(&c1, grpc::health::v1::HealthCheckRequest(), &health_response).ok());
  EXPECT_EQ(health_response.status(), grpc::health::v1::HealthCheckResponse::SERVING);

}

TEST(GraspService, RefineWithoutTheRefinerIsUnimplementedButValidatesFirst) {
  TestServer t(test_config());  // default solver: UnavailableSolver
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  v1::RefineRequest request;
  request.set_robot_id(robot);
  request.set_object_id(object);
  *request.add_candidates() = q_candidate(22, 0.1);
  v1::RefineResponse response;
  grpc::ClientContext c1;
  const grpc::Status status = t.stub->Refine(&c1, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNIMPLEMENTED);
  EXPECT_NE(status.error_message().find("refiner"), std::string::npos);

  request.add_candidates()->mutable_q()->add_values(1.0);  // wrong length
  grpc::ClientContext c2;
  const grpc::Status invalid = t.stub->Refine(&c2, request, &response);
  EXPECT_EQ(invalid.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(invalid.error_message().find("candidates[1].q"), std::string::npos);

  request.clear_candidates();
  grpc::ClientContext c3;
  EXPECT_EQ(t.stub->Refine(&c3, request, &response).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

TEST(GraspService, RefineAnswersEveryCandidateInOrderOnAllWorkers) {
  auto solver = std::make_shared<EchoSolver>(std::chrono::milliseconds(2));
  TestServer t(test_config(2), solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  v1::RefineRequest request;
  request.set_robot_id(robot);
  request.set_object_id(object);
  for (int i = 0; i < 64; ++i) *request.add_candidates() = q_candidate(22, 0.01 * i);
  v1::RefineResponse response;
  grpc::ClientContext context;
  ASSERT_TRUE(t.stub->Refine(&context, request, &response).ok());
  ASSERT_EQ(response.results_size(), 64);
  for (int i = 0; i < 64; ++i) {
    const auto& result = response.results(i);
    EXPECT_EQ(result.candidate_index(), static_cast<unsigned>(i));
    ASSERT_EQ(result.q_size(), 22);
    EXPECT_NEAR(result.q(10), request.candidates(i).q().values(10), 1e-12);
    EXPECT_GT(result.solve_time(), 0.0);
  }
  EXPECT_EQ(solver->max_running.load(), 2);  // both workers were used
}

TEST(GraspService, FullQueueIsResourceExhausted) {
  ServerConfig config = test_config(1);
  config.queue_limit = 8;
  TestServer t(config, std::make_shared<EchoSolver>());
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  v1::RefineRequest request;
  request.set_robot_id(robot);
  request.set_object_id(object);
  for (int i = 0; i < 9; ++i) *request.add_candidates() = q_candidate(22, 0.0);
  v1::RefineResponse response;
  grpc::ClientContext c1;
  const grpc::Status status = t.stub->Refine(&c1, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  request.mutable_candidates()->RemoveLast();
  grpc::ClientContext c2;
  EXPECT_TRUE(t.stub->Refine(&c2, request, &response).ok());  // 8 fit
}

TEST(GraspService, DeadlineStopsTheBatchAndFreesTheWorkers) {
  auto solver = std::make_shared<EchoSolver>(std::chrono::milliseconds(100));
  TestServer t(test_config(2), solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  v1::RefineRequest request;
  request.set_robot_id(robot);
  request.set_object_id(object);
  for (int i = 0; i < 200; ++i) *request.add_candidates() = q_candidate(22, 0.0);  // ~10 s of work
  v1::RefineResponse response;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(300));
  const auto start = Clock::now();
  const grpc::Status status = t.stub->Refine(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);

  // The next request is served at once: the rest of the cancelled batch was skipped.
  request.mutable_candidates()->DeleteSubrange(2, 198);
  grpc::ClientContext next;
  ASSERT_TRUE(t.stub->Refine(&next, request, &response).ok());
  EXPECT_EQ(response.results_size(), 2);
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_LT(elapsed, 2.0);
  EXPECT_LT(solver->calls.load(), 20);
}

TEST(GraspService, ClientCancellationStopsTheBatch) {
  auto solver = std::make_shared<EchoSolver>(std::chrono::milliseconds(100));
  TestServer t(test_config(2), solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  v1::RefineRequest request;
  request.set_robot_id(robot);
  request.set_object_id(object);
  for (int i = 0; i < 200; ++i) *request.add_candidates() = q_candidate(22, 0.0);
  grpc::ClientContext context;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    context.TryCancel();
  });
  v1::RefineResponse response;
  EXPECT_EQ(t.stub->Refine(&context, request, &response).error_code(), grpc::StatusCode::CANCELLED);
  canceller.join();
  const auto start = Clock::now();
  while (t.server.metrics().render_prometheus().find("frogger_queue_depth 0") == std::string::npos &&
         Clock::now() - start < std::chrono::seconds(2)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.0);
  EXPECT_LT(solver->calls.load(), 20);
}

TEST(GraspService, RefineStreamTagsEveryResultWithItsCandidateIndex) {
  auto solver = std::make_shared<EchoSolver>(std::chrono::milliseconds(1));
  TestServer t(test_config(2), solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  grpc::ClientContext context;
  auto stream = t.stub->RefineStream(&context);
  v1::RefineStreamRequest setup;
  setup.mutable_setup()->set_robot_id(robot);
  setup.mutable_setup()->set_object_id(object);
  ASSERT_TRUE(stream->Write(setup));
  constexpr int kCandidates = 100;
  constexpr int kBad = 37;
  std::thread writer([&] {
    for (int i = 0; i < kCandidates; ++i) {
      v1::RefineStreamRequest message;
      if (i == kBad) {
        message.mutable_candidate()->mutable_q()->add_values(0.0);  // wrong length
      } else {
        *message.mutable_candidate() = q_candidate(22, 0.01 * i);
      }
      if (!stream->Write(message)) break;
    }
    stream->WritesDone();
  });
  std::set<unsigned> seen;
  v1::RefineStreamResponse response;
  while (stream->Read(&response)) {
    const unsigned index = response.candidate_index();
    EXPECT_TRUE(seen.insert(index).second) << "duplicate " << index;
    if (index == kBad) {
      ASSERT_TRUE(response.has_error());
      EXPECT_EQ(response.error().code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
      EXPECT_NE(response.error().message().find("candidate.q"), std::string::npos);
    } else {
      ASSERT_TRUE(response.has_result());
      EXPECT_EQ(response.result().candidate_index(), index);
      EXPECT_NEAR(response.result().q(6), 0.01 * index + 0.006, 1e-12);
    }
  }
  writer.join();
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_EQ(seen.size(), static_cast<size_t>(kCandidates));
}

TEST(GraspService, RefineStreamWithABadSetupEndsWithTheStatus) {
  TestServer t(test_config(), std::make_shared<EchoSolver>());
  grpc::ClientContext context;
  auto stream = t.stub->RefineStream(&context);
  v1::RefineStreamRequest setup;
  setup.mutable_setup()->set_robot_id("unknown");
  setup.mutable_setup()->set_object_id("unknown");
  stream->Write(setup);
  stream->WritesDone();
  v1::RefineStreamResponse response;
  EXPECT_FALSE(stream->Read(&response));
  EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST(GraspService, GenerateStreamsTheRequestedNumberOfFeasibleGrasps) {
  auto solver = std::make_shared<EchoSolver>(std::chrono::milliseconds(1));
  TestServer t(test_config(2), solver);
  v1::GenerateRequest request;
  request.set_robot_id(t.register_allegro());
  request.set_object_id(t.register_sphere(0.05));
  request.set_num_grasps(5);
  grpc::ClientContext context;
  auto reader = t.stub->Generate(&context, request);
  v1::GenerateResponse response;
  int received = 0;
  while (reader->Read(&response)) {
    ++received;
    EXPECT_TRUE(response.result().feasible());
    EXPECT_EQ(response.result().candidate_index() % 2, 0u);
    EXPECT_EQ(response.solves(), 2u);
  }
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(received, 5);
}

TEST(GraspService, MetricsEndpointServesPrometheusText) {
  ServerConfig config = test_config();
  config.metrics_address = "127.0.0.1:0";
  TestServer t(config);
  t.register_sphere(0.05);
  grpc::ClientContext context;
  v1::GetObjectRequest missing;
  missing.set_object_id("missing");
  v1::ObjectInfo info;
  t.stub->GetObject(&context, missing, &info);

  httplib::Client client("127.0.0.1", t.server.metrics_port());
  const auto response = client.Get("/metrics");
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 200);
  EXPECT_NE(response->body.find("frogger_requests_total{method=\"RegisterObject\",code=\"OK\"} 1"),
            std::string::npos);
  EXPECT_NE(response->body.find("frogger_requests_total{method=\"GetObject\",code=\"NOT_FOUND\"} 1"),
            std::string::npos);
  EXPECT_NE(response->body.find("frogger_models_cached{kind=\"object\"} 1"), std::string::npos);
}

}  // namespace
}  // namespace frogger::server
