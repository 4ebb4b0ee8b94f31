// Request validation: every bad input names its field; valid inputs convert exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "common/error.hpp"
#include "proto_conversions.hpp"
#include "robot/builtin_robots.hpp"

namespace frogger::server {
namespace {

namespace v1 = frogger::v1;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& error) {
    return error.what();
  }
  return "<no error>";
}

class ConversionsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { robot_ = load_builtin_robot("allegro_rh"); }
  static RobotModelPtr robot_;
};
RobotModelPtr ConversionsTest::robot_;

TEST_F(ConversionsTest, JointVectorRoundTripsThroughTheBasePose) {
  v1::Candidate candidate;
  const Eigen::Vector3d omega(0.3, -0.2, 0.5);
  for (int i = 0; i < robot_->nq(); ++i) candidate.mutable_q()->add_values(0.01 * i);
  for (int i = 0; i < 3; ++i) candidate.mutable_q()->set_values(3 + i, omega[i]);
  const Configuration configuration = to_configuration(*robot_, candidate, "c");
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  EXPECT_TRUE(configuration.base.q_WB.toRotationMatrix().isApprox(expected, 1e-12));
  EXPECT_DOUBLE_EQ(configuration.base.p_WB.y(), 0.01);
  ASSERT_EQ(configuration.joint_positions.size(), robot_->nq() - 6);
  EXPECT_DOUBLE_EQ(configuration.joint_positions[0], 0.06);
}

TEST_F(ConversionsTest, BadJointVectorsNameTheField) {
  v1::Candidate short_q;
  short_q.mutable_q()->add_values(0.0);
  EXPECT_NE(error_of([&] { to_configuration(*robot_, short_q, "candidates[1]"); })
                .find("candidates[1].q: expected 22 values"),
            std::string::npos);

  v1::Candidate nan_q;
  for (int i = 0; i < robot_->nq(); ++i) nan_q.mutable_q()->add_values(0.0);
  nan_q.mutable_q()->set_values(7, std::numeric_limits<double>::quiet_NaN());
  const std::string message = error_of([&] { to_configuration(*robot_, nan_q, "candidates[0]"); });
  EXPECT_NE(message.find("candidates[0].q[7]"), std::string::npos) << message;
  EXPECT_NE(message.find("NaN"), std::string::npos) << message;

  v1::Candidate empty;
  EXPECT_NE(error_of([&] { to_configuration(*robot_, empty, "c"); }).find("set either q or named"),
            std::string::npos);
}

// Found by tests/fuzz/fuzz_requests.cpp: a finite but huge rotation coordinate made the
// rotation vector's norm +inf and the base orientation NaN (issue 12, observation 3).
TEST_F(ConversionsTest, HugeFiniteCoordinatesAreRefusedNotTurnedIntoNaN) {
  v1::Candidate huge_rotation;
  for (int i = 0; i < robot_->nq(); ++i) huge_rotation.mutable_q()->add_values(0.0);
  huge_rotation.mutable_q()->set_values(3, 1e200);
  std::string message = error_of([&] { to_configuration(*robot_, huge_rotation, "candidates[0]"); });
  EXPECT_NE(message.find("candidates[0].q[3] (base_rx): must be within ±1000 (m or rad), got 1e+200"),
            std::string::npos)
      << message;

  v1::Candidate huge_joint;
  auto* named = huge_joint.mutable_named();
  named->mutable_base_pose()->mutable_position()->set_x(-3e7);
  message = error_of([&] { to_configuration(*robot_, huge_joint, "c"); });
  EXPECT_NE(message.find("c.named.base_pose.position.x: must be in [-1000, 1000] m"), std::string::npos) << message;
  named->mutable_base_pose()->mutable_position()->set_x(0.0);
  auto* joint = named->add_joints();
  joint->set_name(robot_->coordinate_names()[8]);
  joint->set_position(1e300);
  message = error_of([&] { to_configuration(*robot_, huge_joint, "c"); });
  EXPECT_NE(message.find("c.named.joints[0].position"), std::string::npos) << message;

  // The largest accepted rotation still gives a unit quaternion.
  huge_rotation.mutable_q()->set_values(3, kMaxCoordinate);
  huge_rotation.mutable_q()->set_values(4, -kMaxCoordinate);
  huge_rotation.mutable_q()->set_values(5, kMaxCoordinate);
  const Configuration configuration = to_configuration(*robot_, huge_rotation, "c");
  EXPECT_TRUE(configuration.base.q_WB.coeffs().allFinite());
  EXPECT_NEAR(configuration.base.q_WB.norm(), 1.0, 1e-12);
}

TEST_F(ConversionsTest, NamedJointsOverrideTheNominalConfiguration) {
  v1::Candidate candidate;
  auto* named = candidate.mutable_named();
  named->mutable_base_pose()->mutable_position()->set_z(0.2);
  auto* joint = named->add_joints();
  joint->set_name(robot_->coordinate_names()[8]);
  joint->set_position(0.25);
  const Configuration configuration = to_configuration(*robot_, candidate, "c");
  EXPECT_DOUBLE_EQ(configuration.base.p_WB.z(), 0.2);
  EXPECT_DOUBLE_EQ(configuration.joint_positions[2], 0.25);
  EXPECT_DOUBLE_EQ(configuration.joint_positions[1], robot_->nominal_q()[7]);
}

TEST_F(ConversionsTest, BadNamedConfigurationsNameTheField) {
  v1::Candidate unknown;
  unknown.mutable_named()->mutable_base_pose();
  unknown.mutable_named()->add_joints()->set_name("no_such_joint");
  EXPECT_NE(error_of([&] { to_configuration(*robot_, unknown, "candidates[2]"); })
                .find("candidates[2].named.joints[0].name"),
            std::string::npos);

  v1::Candidate no_base;
  no_base.mutable_named();
  EXPECT_NE(error_of([&] { to_configuration(*robot_, no_base, "c"); }).find("c.named.base_pose"),
            std::string::npos);

  v1::Candidate bad_quaternion;
  bad_quaternion.mutable_named()->mutable_base_pose()->mutable_orientation()->set_w(2.0);
  EXPECT_NE(error_of([&] { to_configuration(*robot_, bad_quaternion, "c"); })
                .find("c.named.base_pose.orientation: must be a unit quaternion"),
            std::string::npos);
}

TEST(RefineSettings, DefaultsAndRangeChecks) {
  const RefineSettings defaults = to_refine_settings(v1::RefineOptions(), "options");
  EXPECT_EQ(defaults.method, RefineMethod::kFrogger);
  EXPECT_DOUBLE_EQ(defaults.friction_coefficient, 0.7);
  EXPECT_EQ(defaults.pyramid_sides, 4);
  EXPECT_DOUBLE_EQ(defaults.min_normalized_min_weight, 0.3);
  EXPECT_EQ(defaults.max_evaluations, 1000);

  v1::RefineOptions options;
  options.set_friction_coefficient(-1.0);
  EXPECT_NE(error_of([&] { to_refine_settings(options, "options"); })
                .find("options.friction_coefficient"),
            std::string::npos);
  options.Clear();
  options.mutable_tolerances()->set_surface(std::numeric_limits<double>::infinity());
  EXPECT_NE(error_of([&] { to_refine_settings(options, "options"); })
                .find("options.tolerances.surface"),
            std::string::npos);
  options.Clear();
  options.set_edge_margin(0.05);
  EXPECT_NE(error_of([&] { to_refine_settings(options, "options"); }).find("options.edge_margin"),
            std::string::npos);
  options.set_edge_margin(0.004);
  EXPECT_EQ(to_refine_settings(options, "options").edge_margin, 0.004);
  EXPECT_EQ(defaults.edge_margin, 0.0);
  options.Clear();
  options.mutable_tolerances()->set_edge_margin(-1e-3);
  EXPECT_NE(error_of([&] { to_refine_settings(options, "options"); })
                .find("options.tolerances.edge_margin"),
            std::string::npos);
  options.Clear();
  options.set_pyramid_sides(2);
  EXPECT_NE(error_of([&] { to_refine_settings(options, "options"); }).find("options.pyramid_sides"),
            std::string::npos);
  // d_pen: unset stays unset (the robot's applies in the scene); an explicit value, 0 included, is kept.
  EXPECT_FALSE(defaults.fingertip_penetration.has_value());
  options.Clear();
  options.set_fingertip_penetration(0.0);
  EXPECT_EQ(to_refine_settings(options, "options").fingertip_penetration, std::optional<double>(0.0));
  options.set_fingertip_penetration(3e-3);
  EXPECT_EQ(to_refine_settings(options, "options").fingertip_penetration, std::optional<double>(3e-3));
  options.set_fingertip_penetration(0.02);
  EXPECT_NE(error_of([&] { to_refine_settings(options, "options"); }).find("options.fingertip_penetration"),
            std::string::npos);
}

TEST(CandidateSeed, DependsOnSeedAndIndexOnly) {
  EXPECT_EQ(candidate_seed(1, 5), candidate_seed(1, 5));
  EXPECT_NE(candidate_seed(1, 5), candidate_seed(1, 6));
  EXPECT_NE(candidate_seed(1, 5), candidate_seed(2, 5));
}

TEST(ObjectSource, PrimitivesAndMeshesAreValidated) {
  v1::RegisterObjectRequest request;
  request.mutable_primitive()->mutable_box()->mutable_size()->set_x(0.1);
  EXPECT_NE(error_of([&] { to_object_source(request); }).find("primitive.box.size"),
            std::string::npos);
  request.mutable_mesh()->set_data("x");
  request.mutable_mesh()->set_scale(0.0);
  EXPECT_NE(error_of([&] { to_object_source(request); }).find("mesh.scale"), std::string::npos);
  EXPECT_NE(error_of([&] { to_object_source(v1::RegisterObjectRequest()); }).find("source"),
            std::string::npos);

  // Sizes whose volume would overflow are refused by name.
  v1::RegisterObjectRequest sphere;
  sphere.mutable_primitive()->mutable_sphere()->set_radius(1e200);
  EXPECT_NE(error_of([&] { to_object_source(sphere); }).find("primitive.sphere.radius: must be in [0.0001, 10] m"),
            std::string::npos);
  sphere.mutable_primitive()->mutable_sphere()->set_radius(4.1061216275262597e-265);  // volume 0
  EXPECT_NE(error_of([&] { to_object_source(sphere); })
                .find("primitive.sphere.radius: must be in [0.0001, 10] m, got 4.10612e-265"),
            std::string::npos);
  v1::RegisterObjectRequest box;
  auto* size = box.mutable_primitive()->mutable_box()->mutable_size();
  size->set_x(0.1);
  size->set_y(1e300);
  size->set_z(0.1);
  EXPECT_NE(error_of([&] { to_object_source(box); }).find("primitive.box.size.y: must be in [0.0001, 10] m"),
            std::string::npos);
}

TEST(ContentIds, SameContentSameIdDifferentContentDifferentId) {
  const ObjectSource a = Primitive::sphere(0.05), b = Primitive::sphere(0.05);
  const ObjectSource c = Primitive::sphere(0.06);
  EXPECT_EQ(object_content_id(a), object_content_id(b));
  EXPECT_NE(object_content_id(a), object_content_id(c));
  const ObjectSource mesh1 = MeshObjectSource{{"bytes", "OBJ", 1.0}, {}};
  const ObjectSource mesh2 = MeshObjectSource{{"bytes", "obj", 1.0}, {}};
  const ObjectSource mesh3 = MeshObjectSource{{"bytes", "obj", 0.001}, {}};
  EXPECT_EQ(object_content_id(mesh1), object_content_id(mesh2));  // the hint is normalized
  EXPECT_NE(object_content_id(mesh1), object_content_id(mesh3));
  // Convex pieces are part of the content.
  const ObjectSource pieces1 = MeshObjectSource{{"bytes", "obj", 1.0}, {{"p", "obj", 1.0}}};
  const ObjectSource pieces2 = MeshObjectSource{{"bytes", "obj", 1.0}, {{"q", "obj", 1.0}}};
  EXPECT_NE(object_content_id(mesh2), object_content_id(pieces1));
  EXPECT_NE(object_content_id(pieces1), object_content_id(pieces2));

  RobotSource r1{"<robot/>", "{}", {{"b.stl", "B"}, {"a.stl", "A"}}};
  RobotSource r2{"<robot/>", "{}", {{"a.stl", "A"}, {"b.stl", "B"}}};
  RobotSource r3{"<robot/>", "{}", {{"a.stl", "A"}, {"b.stl", "C"}}};
  EXPECT_EQ(robot_content_id(r1), robot_content_id(r2));  // mesh order does not matter
  EXPECT_NE(robot_content_id(r1), robot_content_id(r3));
}

}  // namespace
}  // namespace frogger::server
