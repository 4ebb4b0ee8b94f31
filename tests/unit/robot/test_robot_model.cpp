// RobotModel contents: configuration layout, bounds, shapes, couplings, collision pairs,
// nominal configuration, helpers, and the built-in robots.

#include <cmath>
#include <numbers>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "robot/convex_hull.hpp"
#include "robot/robot_model.hpp"
#include "robot_test_support.hpp"

namespace frogger {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using test::load_test_robot;

TEST(RobotModel, FloatingChainLayoutIsDepthFirstInDocumentOrder) {
  const RobotModelPtr model = load_test_robot("chain.urdf", "chain_floating.hand.json").model;
  EXPECT_EQ(model->name(), "chain_floating");
  EXPECT_TRUE(model->has_floating_base());
  ASSERT_EQ(model->nq(), 10);
  EXPECT_THAT(model->coordinate_names(),
              ElementsAre("base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz", "shoulder",
                          "elbow", "finger", "slider"));
  ASSERT_EQ(model->links().size(), 7u);
  const char* expected_links[] = {"base", "upper", "fore", "wrist", "tip", "carriage", "sensor"};
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(model->links()[i].name, expected_links[i]);
  EXPECT_EQ(model->link(0).parent_joint, -1);
  for (const Joint& joint : model->joints()) EXPECT_LT(joint.parent_link, joint.child_link);
  EXPECT_EQ(model->coordinate_index("slider"), 9);
  EXPECT_EQ(model->joint(model->joint_index("wrist_mount")).q_index, -1);
  // tip is moved by shoulder, elbow and finger (not by the fixed wrist_mount).
  const Link& tip = model->link(model->link_index("tip"));
  ASSERT_EQ(tip.supporting_joints.size(), 3u);
  EXPECT_EQ(model->joint(tip.supporting_joints[2]).name, "finger");
}

TEST(RobotModel, FixedChainHasNoBaseCoordinates) {
  const RobotModelPtr model = load_test_robot("chain.urdf", "chain_fixed.hand.json").model;
  EXPECT_FALSE(model->has_floating_base());
  EXPECT_EQ(model->nq(), 4);
  EXPECT_EQ(model->coordinate_names().front(), "shoulder");
}

TEST(RobotModel, JointTypesAxesAndBounds) {
  const RobotModelPtr model = load_test_robot("chain.urdf", "chain_floating.hand.json").model;
  const Joint& shoulder = model->joint(model->joint_index("shoulder"));
  EXPECT_EQ(shoulder.type, JointType::kRevolute);
  EXPECT_NEAR(shoulder.axis.norm(), 1.0, 1e-15);
  EXPECT_NEAR(shoulder.axis.y(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(model->joint(model->joint_index("elbow")).type, JointType::kContinuous);
  EXPECT_EQ(model->joint(model->joint_index("slider")).type, JointType::kPrismatic);

  const Eigen::VectorXd& lo = model->q_lower();
  const Eigen::VectorXd& hi = model->q_upper();
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isinf(lo[i]) && lo[i] < 0);
    EXPECT_TRUE(std::isinf(hi[i]) && hi[i] > 0);
  }
  for (int i = 3; i < 6; ++i) EXPECT_DOUBLE_EQ(hi[i], std::numbers::pi);
  EXPECT_DOUBLE_EQ(lo[6], -1.5);
  EXPECT_DOUBLE_EQ(hi[6], 2.0);
  EXPECT_DOUBLE_EQ(lo[7], -2.0 * std::numbers::pi);  // continuous
  EXPECT_DOUBLE_EQ(hi[9], 0.2);
  EXPECT_DOUBLE_EQ(model->velocity_limits()[6], 3.0);
  EXPECT_TRUE(std::isinf(model->velocity_limits()[7]));  // continuous without <limit>
}

TEST(RobotModel, CollisionShapesOfEveryKind) {
  const RobotModelPtr model = load_test_robot("chain.urdf", "chain_floating.hand.json").model;
  EXPECT_EQ(model->num_collision_shapes(), 7);
  const auto shape_of = [&](const std::string& link) -> const CollisionShape& {
    return model->link(model->link_index(link)).collision_shapes.at(0);
  };
  EXPECT_EQ(shape_of("base").type, ShapeType::kBox);
  EXPECT_EQ(shape_of("base").box_size, Eigen::Vector3d(0.2, 0.1, 0.1));
  EXPECT_NEAR(shape_of("base").X_LG.translation().z(), 0.05, 1e-15);

  const CollisionShape& capsule = shape_of("upper");
  EXPECT_EQ(capsule.type, ShapeType::kCapsule);
  const auto* fcl_capsule = dynamic_cast<const fcl::Capsuled*>(capsule.geometry.get());
  ASSERT_NE(fcl_capsule, nullptr);
  EXPECT_DOUBLE_EQ(fcl_capsule->radius, 0.02);
  EXPECT_DOUBLE_EQ(fcl_capsule->lz, 0.15);

  EXPECT_EQ(shape_of("fore").type, ShapeType::kCylinder);
  EXPECT_EQ(shape_of("tip").type, ShapeType::kSphere);
  EXPECT_DOUBLE_EQ(shape_of("tip").radius, 0.012);

  // The mesh is a unit cube plus an interior point, scaled by (0.02, 0.03, 0.04).
  const CollisionShape& mesh = shape_of("wrist");
  EXPECT_EQ(mesh.type, ShapeType::kConvexMesh);
  ASSERT_NE(mesh.hull_vertices, nullptr);
  EXPECT_EQ(mesh.hull_vertices->size(), 8u);
  for (const Eigen::Vector3d& v : *mesh.hull_vertices) {
    EXPECT_NEAR(std::abs(v.x()), 0.01, 1e-12);
    EXPECT_NEAR(std::abs(v.y()), 0.015, 1e-12);
    EXPECT_NEAR(std::abs(v.z()), 0.02, 1e-12);
  }
  EXPECT_EQ(mesh.hull_triangles->size(), 12u);
  ASSERT_NE(dynamic_cast<const fcl::Convexd*>(mesh.geometry.get()), nullptr);
  for (const auto& link : model->links()) {
    for (const auto& shape : link.collision_shapes) EXPECT_NE(shape.geometry, nullptr);
  }
}

TEST(ConvexHull, TrianglesFaceOutwardAndEnclose) {
  // Oracle: for a convex hull every vertex lies behind every face plane, and the triangles'
  // signed volumes (divergence theorem) add up to the true volume.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 200; ++i) points.emplace_back(normal(rng), normal(rng), normal(rng));
  const ConvexHull hull = convex_hull_of_points(points, "random cloud");
  double volume = 0.0;
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d& b = hull.vertices[static_cast<size_t>(t[1])];
    const Eigen::Vector3d& c = hull.vertices[static_cast<size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    for (const Eigen::Vector3d& p : points) EXPECT_LE(n.dot(p - a), 1e-9);
    volume += a.dot(b.cross(c)) / 6.0;
  }
  EXPECT_GT(volume, 0.0);

  // Unit cube: volume exactly 1.
  std::vector<Eigen::Vector3d> cube;
  for (int i = 0; i < 8; ++i) cube.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  cube.emplace_back(0.5, 0.5, 0.5);
  const ConvexHull cube_hull = convex_hull_of_points(cube, "cube");
  double cube_volume = 0.0;
  for (const Eigen::Vector3i& t : cube_hull.triangles) {
    cube_volume += cube_hull.vertices[static_cast<size_t>(t[0])].dot(
                       cube_hull.vertices[static_cast<size_t>(t[1])].cross(
                           cube_hull.vertices[static_cast<size_t>(t[2])])) / 6.0;
  }
  EXPECT_NEAR(cube_volume, 1.0, 1e-12);
  EXPECT_EQ(cube_hull.vertices.size(), 8u);
}

TEST(RobotModel, CollisionPairsSkipAdjacentWeldedAndIgnoredLinks) {
  const RobotModelPtr model = load_test_robot("chain.urdf", "chain_floating.hand.json").model;
  std::vector<std::pair<std::string, std::string>> names;
  for (const auto& [a, b] : model->collision_pairs()) {
    names.emplace_back(model->link(a).name, model->link(b).name);
  }
  using P = std::pair<std::string, std::string>;
  EXPECT_THAT(names, ElementsAre(P("base", "fore"), P("base", "wrist"), P("base", "tip"),
                                 P("upper", "tip"), P("upper", "carriage"), P("upper", "sensor"),
                                 P("fore", "carriage"), P("fore", "sensor"), P("wrist", "carriage"),
                                 P("wrist", "sensor"), P("tip", "carriage"), P("tip", "sensor")));
  // Bodies welded by fixed joints share an id.
  EXPECT_EQ(model->link(model->link_index("fore")).rigid_body,
            model->link(model->link_index("wrist")).rigid_body);
}

TEST(RobotModel, FingertipsPalmNominal) {
  const RobotModelPtr model = load_test_robot("chain.urdf", "chain_floating.hand.json").model;
  ASSERT_EQ(model->fingertips().size(), 2u);
  EXPECT_EQ(model->fingertips()[0].name, "tip");
  EXPECT_EQ(model->fingertips()[0].link, model->link_index("tip"));
  EXPECT_EQ(model->fingertips()[0].p_LC, Eigen::Vector3d(0, 0, 0.03));
  EXPECT_DOUBLE_EQ(model->fingertips()[1].radius, 0.01);
  EXPECT_EQ(model->palm().link, 0);
  EXPECT_EQ(model->palm().normal_L, Eigen::Vector3d::UnitX());
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(10);
  expected[6] = 0.4;
  expected[7] = -0.3;
  expected[9] = 0.05;
  EXPECT_EQ(model->nominal_q(), expected);
  EXPECT_TRUE(model->warnings().empty());
}

TEST(RobotModel, MimicCouplingRows) {
  const RobotModelPtr model = load_test_robot("mimic.urdf", "mimic.hand.json").model;
  ASSERT_EQ(model->couplings().size(), 1u);
  const CouplingConstraint& c = model->couplings()[0];
  EXPECT_EQ(model->joint(c.follower_joint).name, "distal");
  EXPECT_EQ(model->joint(c.leader_joint).name, "proximal");
  EXPECT_DOUBLE_EQ(c.multiplier, 0.3442622950819672);
  EXPECT_DOUBLE_EQ(c.offset, 0.1);
  const Eigen::MatrixXd& A = model->coupling_A();
  const Eigen::VectorXd& b = model->coupling_b();
  ASSERT_EQ(A.rows(), 1);
  ASSERT_EQ(A.cols(), model->nq());
  const int leader = model->coordinate_index("proximal");
  const int follower = model->coordinate_index("distal");
  for (int i = 0; i < model->nq(); ++i) {
    const double expected = i == follower ? 1.0 : i == leader ? -0.3442622950819672 : 0.0;
    EXPECT_DOUBLE_EQ(A(0, i), expected);
  }
  EXPECT_DOUBLE_EQ(b[0], -0.1);
  // The nominal follower is derived from the leader, so the nominal pose obeys A q + b = 0.
  EXPECT_NEAR((A * model->nominal_q() + b).norm(), 0.0, 1e-15);
  EXPECT_NEAR(model->nominal_q()[follower], 0.3442622950819672 + 0.1, 1e-15);
}

TEST(RobotModel, NameLookupsThrowNamingTheName) {
  const RobotModelPtr model = load_test_robot("chain.urdf", "chain_floating.hand.json").model;
  try {
    model->link_index("no_such_link");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_link"));
  }
  EXPECT_THROW(model->joint_index("nope"), InputError);
  EXPECT_THROW(model->coordinate_index("wrist_mount"), InputError);
}

TEST(RobotModel, FromStringsResolvesMeshesThroughTheResolver) {
  const auto dir = test::robot_test_data();
  std::vector<std::string> requested;
  const MeshResolver resolver = [&](const std::string& filename) {
    requested.push_back(filename);
    return test::read_text(dir / filename);
  };
  const RobotModelPtr model =
      RobotModel::from_strings(test::read_text(dir / "chain.urdf"),
                               test::read_text(dir / "chain_fixed.hand.json"), resolver);
  EXPECT_THAT(requested, ElementsAre("cube.obj"));
  EXPECT_EQ(model->nq(), 4);
}

TEST(BuiltinRobots, LoadWithoutWarningsAndConsistentLayout) {
  // The assets are committed: every one of them must be found (a missing one is a failure).
  const std::vector<std::string> names = builtin_robot_names();
  EXPECT_THAT(names, ::testing::ElementsAre("allegro_rh", "barrett_bh280", "fr3_allegro_rh"))
      << "in " << assets_directory() << "/robots";
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const RobotModelPtr model = load_builtin_robot(name);
    EXPECT_EQ(model->name(), name);
    EXPECT_TRUE(model->warnings().empty()) << model->warnings().front();
    EXPECT_FALSE(model->fingertips().empty());
    EXPECT_EQ(static_cast<int>(model->coordinate_names().size()), model->nq());
    EXPECT_TRUE((model->nominal_q().array() >= model->q_lower().array()).all());
    EXPECT_TRUE((model->nominal_q().array() <= model->q_upper().array()).all());
    EXPECT_NEAR((model->coupling_A() * model->nominal_q() + model->coupling_b()).norm(), 0.0, 1e-12);
    for (const auto& [a, b] : model->collision_pairs()) {
      EXPECT_NE(model->link(a).rigid_body, model->link(b).rigid_body);
    }
  }
}

TEST(BuiltinRobots, AllegroHasTheDocumentedShape) {
  const RobotModelPtr model = load_builtin_robot("allegro_rh");
  EXPECT_EQ(model->nq(), 22);
  EXPECT_EQ(model->fingertips().size(), 4u);
}

// A hand's d_pen follows from its tips (README, "Why our grasps drop"): below the paper's 3 mm
// only where every fingertip's contact surface is a collision sphere of its link (the spec's
// radius, the contact point on it), whose overlap with the object is the signed distance
// d_pen bounds; Barrett's distal links are cylinders and keep 3 mm.
TEST(BuiltinRobots, FingertipPenetrationFollowsTheTipGeometry) {
  for (const std::string& name : builtin_robot_names()) {
    SCOPED_TRACE(name);
    const RobotModelPtr model = load_builtin_robot(name);
    bool sphere_tips = true;
    for (const Fingertip& tip : model->fingertips()) {
      bool on_a_sphere = false;
      for (const CollisionShape& shape : model->link(tip.link).collision_shapes) {
        on_a_sphere = on_a_sphere || (shape.type == ShapeType::kSphere && std::abs(shape.radius - tip.radius) < 1e-9 &&
                                      std::abs((tip.p_LC - shape.X_LG.translation()).norm() - tip.radius) < 1e-6);
      }
      sphere_tips = sphere_tips && on_a_sphere;
    }
    EXPECT_EQ(model->fingertip_penetration(), sphere_tips ? 1e-3 : 3e-3);
  }
  EXPECT_EQ(load_builtin_robot("allegro_rh")->fingertip_penetration(), 1e-3);
  EXPECT_EQ(load_builtin_robot("fr3_allegro_rh")->fingertip_penetration(), 1e-3);
  EXPECT_EQ(load_builtin_robot("barrett_bh280")->fingertip_penetration(), 3e-3);
}

TEST(BuiltinRobots, UnknownNameListsTheAvailableOnes) {
  try {
    load_builtin_robot("no_such_robot");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_robot"));
    EXPECT_THAT(e.what(), HasSubstr("available"));
  }
}

}  // namespace
}  // namespace frogger
