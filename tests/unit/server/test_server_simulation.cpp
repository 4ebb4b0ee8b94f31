// Evaluate's physics check on the real frogger-server (label integration, built with MuJoCo):
// the server's SimulationResult equals engine/sim's simulate_grasp() run in this process on the
// same q (an independent path: no server code), a grasp with the fingers off the object fails,
// the non-convex built-ins and meshes registered with a decomposition simulate as their convex
// pieces, bad options and pieces are rejected naming the field, and a deadline stops a
// simulation without stopping the server.
#include <gtest/gtest.h>

#include <chrono>

#include "frogger/client/client.hpp"
#include "object/builtin_objects.hpp"
#include "object/mesh_loading.hpp"
#include "robot/convex_hull.hpp"
#include "robot/base_pose.hpp"
#include "robot/builtin_robots.hpp"
#include "server_process.hpp"
#include "sim/grasp_simulation.hpp"
#include "sim/object_collision.hpp"
#include "sim/sim_scene.hpp"

namespace frogger {
namespace {

using frogger::testing::ServerProcess;
using Clock = std::chrono::steady_clock;

class ServerSimulation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess({"--address", "127.0.0.1:0", "--metrics-address", "off", "--threads", "2",
                                 "--log-level", "error", "--drain-timeout", "10"});
    ASSERT_FALSE(server_->target().empty()) << "frogger-server did not start";
    // One feasible grasp of the analytic sphere from the server itself (Generate, seeded).
    Client client(options());
    v1::GenerateRequest generate;
    generate.set_robot_id("allegro_rh");
    generate.set_object_id("analytic_sphere");
    generate.mutable_options()->set_seed(0);
    generate.set_num_grasps(1);
    generate.set_time_limit(60.0);
    const auto grasps = client.generate(generate, [](const v1::GenerateResponse&) {});
    ASSERT_EQ(grasps.size(), 1u);
    sphere_grasp_ = new v1::GraspResult(grasps[0].result());
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->terminate(std::chrono::seconds(20)), 0);
    delete server_;
    delete sphere_grasp_;
    server_ = nullptr;
  }
  static ClientOptions options() {
    ClientOptions o;
    o.target = server_->target();
    o.connect_timeout = std::chrono::milliseconds(10000);
    return o;
  }
  static v1::EvaluateRequest request(const std::string& object, const google::protobuf::RepeatedField<double>& q) {
    v1::EvaluateRequest r;
    r.set_robot_id("allegro_rh");
    r.set_object_id(object);
    r.add_grasps()->mutable_q()->mutable_values()->Assign(q.begin(), q.end());
    r.mutable_simulation()->set_seed(4);
    return r;
  }

  static inline ServerProcess* server_ = nullptr;
  static inline v1::GraspResult* sphere_grasp_ = nullptr;
};

TEST_F(ServerSimulation, EqualsTheEngineInProcess) {
  ASSERT_TRUE(sphere_grasp_->feasible());
  Client client(options());
  const v1::GraspResult result = client.evaluate(request("analytic_sphere", sphere_grasp_->q())).at(0);
  ASSERT_TRUE(result.has_simulation());
  const v1::SimulationResult& remote = result.simulation();

  // The same grasp in this process, its base pose read from the API's q the one way every
  // consumer reads it (configuration_from_absolute_q).
  SimSceneSpec spec;
  spec.robot = load_builtin_robot("allegro_rh");
  spec.object = load_builtin_object("analytic_sphere");
  spec.object_geometry = object_collision_geometry(*spec.object);
  KinematicsData kinematics(*spec.robot);
  spec.q = configuration_to_q(*spec.robot, kinematics,
                              configuration_from_absolute_q(
                                  *spec.robot, Eigen::Map<const Eigen::VectorXd>(sphere_grasp_->q().data(),
                                                                                 sphere_grasp_->q_size())));
  spec.R_ref = kinematics.R_ref;
  spec.options.seed = 4;
  const SimScene scene(spec);
  const GraspSimulationResult local = simulate_grasp(scene);

  EXPECT_TRUE(local.shaky_pickup.success) << local.shaky_pickup.failed_phase;
  EXPECT_EQ(remote.shaky_pickup_success(), local.shaky_pickup.success);
  EXPECT_EQ(remote.max_translation(), local.shaky_pickup.max_translation_m);
  EXPECT_EQ(remote.max_rotation(), local.shaky_pickup.max_rotation_rad);
  EXPECT_EQ(remote.failed_phase(), local.shaky_pickup.failed_phase);
  EXPECT_EQ(remote.gravity_success(), local.gravity_success);
  EXPECT_EQ(static_cast<int>(remote.gravity_successes()), local.gravity_successes);
  ASSERT_EQ(remote.gravity_episodes_size(), 6);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(remote.gravity_episodes(k).max_drift(), local.gravity_episodes[static_cast<size_t>(k)].max_drift_m);
  }
  EXPECT_EQ(static_cast<int>(remote.fingertips_in_contact()), local.fingertips_in_contact);
  EXPECT_EQ(remote.squeeze_drift(), local.squeeze_drift_m);
  EXPECT_EQ(remote.penetration(), local.penetration_m);
  EXPECT_EQ(remote.object_geometry(), "primitive");
  EXPECT_GT(remote.simulated_time(), 5.0);
  EXPECT_GT(remote.wall_time(), 0.0);
}

TEST_F(ServerSimulation, FingersOffTheObjectFailAndNonConvexBuiltinsUseTheirPieces) {
  Client client(options());
  // The sphere grasp with the hand 30 cm above the bracket: nothing holds it.
  v1::EvaluateRequest far = request("l_bracket", sphere_grasp_->q());
  v1::JointVector* q = far.mutable_grasps(0)->mutable_q();
  q->set_values(2, q->values(2) + 0.3);  // base z: 30 cm up
  far.mutable_simulation()->set_gravity_test(false);
  const v1::SimulationResult r = client.evaluate(far).at(0).simulation();
  EXPECT_FALSE(r.shaky_pickup_success());
  EXPECT_EQ(r.fingertips_in_contact(), 0u);
  EXPECT_EQ(r.object_geometry(), "convex_pieces");
  EXPECT_EQ(r.gravity_episodes_size(), 0);
  EXPECT_TRUE(r.warnings().empty()) << r.warnings(0);
}

// A mesh registered with its convex decomposition collides as the pieces; the same mesh
// without them as its hull, with the warning; bad pieces are refused naming the field.
TEST_F(ServerSimulation, RegisteredMeshCollidesAsItsConvexPieces) {
  Client client(options());
  v1::RegisterObjectRequest plain;
  plain.mutable_mesh()->set_data(to_obj_text(builtin_object_mesh("l_bracket"), "l_bracket"));
  plain.mutable_mesh()->set_format("obj");
  v1::RegisterObjectRequest with_pieces = plain;
  for (const ConvexPiece& piece : builtin_object_convex_pieces("l_bracket")) {
    const ConvexHull hull = convex_hull_of_points(piece, "piece");
    v1::MeshSource* source = with_pieces.add_convex_pieces();
    source->set_data(to_obj_text(TriangleMesh{hull.vertices, hull.triangles}, "piece"));
    source->set_format("obj");
  }
  const std::string plain_id = client.register_object(plain);
  v1::ObjectInfo info;
  const std::string pieces_id = client.register_object(with_pieces, &info);
  EXPECT_NE(plain_id, pieces_id);  // the pieces are part of the content
  EXPECT_EQ(info.convex_pieces(), 2u);

  for (const auto& [id, kind] : {std::pair{plain_id, "convex_hull"}, std::pair{pieces_id, "convex_pieces"}}) {
    v1::EvaluateRequest far = request(id, sphere_grasp_->q());
    v1::JointVector* q = far.mutable_grasps(0)->mutable_q();
    q->set_values(2, q->values(2) + 0.3);
    far.mutable_simulation()->set_gravity_test(false);
    const v1::SimulationResult r = client.evaluate(far).at(0).simulation();
    EXPECT_EQ(r.object_geometry(), kind);
    const bool warned = r.warnings_size() > 0 && r.warnings(0).find("non-convex") != std::string::npos;
    EXPECT_EQ(warned, std::string(kind) == "convex_hull") << kind;
  }

  const auto refused = [&](const v1::RegisterObjectRequest& bad) {
    try {
      client.register_object(bad);
    } catch (const ClientError& e) {
      EXPECT_EQ(e.code(), grpc::StatusCode::INVALID_ARGUMENT);
      return e.server_message();
    }
    return std::string("accepted");
  };
  v1::RegisterObjectRequest garbage = plain;
  garbage.add_convex_pieces()->set_data("not a mesh at all");
  EXPECT_NE(refused(garbage).find("convex_pieces[0]"), std::string::npos);
  v1::RegisterObjectRequest flat = plain;  // four coplanar points: no volume to collide
  flat.add_convex_pieces()->set_data("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  flat.mutable_convex_pieces(0)->set_format("obj");
  EXPECT_NE(refused(flat).find("convex_pieces[0]"), std::string::npos);
  v1::RegisterObjectRequest primitive;
  primitive.mutable_primitive()->mutable_sphere()->set_radius(0.03);
  *primitive.add_convex_pieces() = plain.mesh();
  EXPECT_NE(refused(primitive).find("convex_pieces"), std::string::npos);
}

TEST_F(ServerSimulation, BadOptionsNameTheField) {
  Client client(options());
  v1::EvaluateRequest bad = request("analytic_sphere", sphere_grasp_->q());
  bad.mutable_simulation()->set_squeeze_depth(0.5);
  try {
    client.evaluate(bad);
    FAIL() << "accepted a 0.5 m squeeze";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(e.server_message().find("simulation.squeeze_depth"), std::string::npos) << e.server_message();
  }
  bad = request("analytic_sphere", sphere_grasp_->q());
  bad.mutable_simulation()->set_contact_dimension(5);
  EXPECT_THROW(client.evaluate(bad), ClientError);
  bad = request("analytic_sphere", sphere_grasp_->q());
  bad.mutable_simulation()->set_friction_coefficient(std::nan(""));
  EXPECT_THROW(client.evaluate(bad), ClientError);
}

TEST_F(ServerSimulation, ADeadlineStopsTheSimulationAndTheServerGoesOn) {
  ClientOptions short_calls = options();
  short_calls.call_timeout = std::chrono::milliseconds(300);
  Client impatient(short_calls);
  v1::EvaluateRequest slow = request("analytic_sphere", sphere_grasp_->q());
  for (int i = 0; i < 3; ++i) *slow.add_grasps() = slow.grasps(0);  // 4 grasps, seconds of work
  const auto start = Clock::now();
  try {
    impatient.evaluate(slow);
    FAIL() << "four simulations finished within 300 ms";
  } catch (const ClientError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::DEADLINE_EXCEEDED) << e.what();
  }
  // The workers stop within ~0.1 s of simulated time: the next request is not queued behind
  // the abandoned ones. Evaluate without simulation answers at once.
  Client client(options());
  v1::EvaluateRequest quick = request("analytic_sphere", sphere_grasp_->q());
  quick.clear_simulation();
  const v1::GraspResult result = client.evaluate(quick).at(0);
  EXPECT_FALSE(result.has_simulation());
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 2.5);
}

}  // namespace
}  // namespace frogger
