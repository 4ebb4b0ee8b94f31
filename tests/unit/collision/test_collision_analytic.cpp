// Collision constraints at known poses: FCL's conventions, analytic values and witness points
// of both signs, activation cut-off, pair lists and settings validation.

#include <cmath>
#include <numbers>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "collision/collision_evaluator.hpp"
#include "collision/collision_scene.hpp"
#include "collision_test_support.hpp"
#include "common/error.hpp"
#include "object/object_model.hpp"
#include "robot/builtin_robots.hpp"

namespace frogger {
namespace {

using test::box_xml;
using test::capsule_xml;
using test::constraint_values;
using test::sphere_xml;

constexpr double kEpa = 1e-5;  // EPA (overlap) accuracy of FCL's libccd solver, measured

// Overlaps come from FCL collide(): the deepest points are only known up to a shift along the
// normal (which leaves the gradient unchanged), and MPR's normal to ~2e-3.
void expect_on_normal_line(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                           const Eigen::Vector3d& normal) {
  EXPECT_LT((actual - expected).cross(normal).norm(), 2e-4)
      << actual.transpose() << " vs " << expected.transpose();
}

fcl::Transform3d at(double x, double y, double z, double yaw = 0.0) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.translation() << x, y, z;
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

double fcl_distance(const fcl::CollisionGeometryd& a, const fcl::Transform3d& ta,
                    const fcl::CollisionGeometryd& b, const fcl::Transform3d& tb,
                    fcl::DistanceResultd& result) {
  const fcl::DistanceRequestd request(true, true, 0.0, 0.0, 1e-8, fcl::GST_LIBCCD);
  result.clear();
  return fcl::distance(&a, ta, &b, tb, request, result);
}

// The conventions the evaluator relies on, checked on FCL 0.7 itself.
TEST(FclConventions, NearestPointsOfShapesAreInTheWorldFrameFirstOnFirst) {
  fcl::Sphered small(0.1), large(0.2);
  fcl::DistanceResultd r;
  EXPECT_NEAR(fcl_distance(small, at(1, 2, 3), large, at(1.5, 2, 3, 0.4), r), 0.2, 1e-9);
  EXPECT_TRUE(r.nearest_points[0].isApprox(Eigen::Vector3d(1.1, 2, 3), 1e-9));
  EXPECT_TRUE(r.nearest_points[1].isApprox(Eigen::Vector3d(1.3, 2, 3), 1e-9));
  // Overlapping: signed (collide), each point the deepest of its body inside the other.
  EXPECT_NEAR(fcl_distance(small, at(1, 2, 3), large, at(1.25, 2, 3), r), -0.05, kEpa);
  EXPECT_NEAR((r.nearest_points[0] - Eigen::Vector3d(1.1, 2, 3)).norm(), 0.0, 1e-4);
  EXPECT_NEAR((r.nearest_points[1] - Eigen::Vector3d(1.05, 2, 3)).norm(), 0.0, 1e-4);

  fcl::Boxd box(0.2, 0.2, 0.2);
  EXPECT_NEAR(fcl_distance(box, at(1, 2, 3), box, at(1.5, 2, 3), r), 0.3, 1e-9);
  EXPECT_NEAR(r.nearest_points[0].x(), 1.1, 1e-9);
  EXPECT_NEAR(r.nearest_points[1].x(), 1.4, 1e-9);
  EXPECT_NEAR(r.nearest_points[0].y(), r.nearest_points[1].y(), 1e-9);
  EXPECT_GT(r.nearest_points[0].y(), 1.89);  // world frame: near y = 2, not the local 0
  EXPECT_NEAR(fcl_distance(box, at(1, 2, 3), box, at(1.15, 2, 3), r), -0.05, kEpa);
  EXPECT_NEAR(r.nearest_points[0].x(), 1.1, 1e-4);
  EXPECT_NEAR(r.nearest_points[1].x(), 1.05, 1e-4);
}

TEST(FclConventions, BvhShapeDistanceReportsTheMeshPointFirstWhateverTheOrder) {
  auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? 0.1 : -0.1);
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::vector<fcl::Triangle> t;
  for (const auto& x : f) t.emplace_back(x[0], x[1], x[2]);
  mesh->beginModel();
  mesh->addSubModel(v, t);
  mesh->endModel();
  mesh->computeLocalAABB();
  fcl::Boxd box(0.2, 0.2, 0.2);
  fcl::DistanceResultd r;
  const fcl::DistanceRequestd request(true, false, 0.0, 0.0, 1e-8, fcl::GST_LIBCCD);
  fcl::distance(mesh.get(), at(1, 2, 3), &box, at(1.5, 2, 3), request, r);
  EXPECT_NEAR(r.min_distance, 0.3, 1e-9);
  EXPECT_NEAR(r.nearest_points[0].x(), 1.1, 1e-9);  // on the mesh, world frame
  EXPECT_NEAR(r.nearest_points[1].x(), 1.4, 1e-9);
  r.clear();
  fcl::distance(&box, at(1.5, 2, 3), mesh.get(), at(1, 2, 3), request, r);
  EXPECT_NEAR(r.nearest_points[0].x(), 1.1, 1e-9);  // still the mesh point first: not swapped
}

struct Fixture {
  std::shared_ptr<const CollisionScene> scene;
  std::unique_ptr<CollisionEvaluator> evaluator;
  std::unique_ptr<KinematicsData> kin;
  Fixture(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object, CollisionSettings s) {
    scene = std::make_shared<CollisionScene>(robot, object, Eigen::Isometry3d::Identity(), s);
    evaluator = std::make_unique<CollisionEvaluator>(scene);
    kin = std::make_unique<KinematicsData>(*robot);
  }
  Eigen::VectorXd g(const Eigen::VectorXd& q, Eigen::MatrixXd* dg = nullptr) {
    return constraint_values(*evaluator, *kin, q, dg);
  }
  Eigen::VectorXd exact(const Eigen::VectorXd& q) {
    forward_kinematics(scene->robot(), *kin, q);
    Eigen::VectorXd phi(scene->num_constraints());
    evaluator->exact_signed_distances(*kin, phi);
    return phi;
  }
};

CollisionSettings wide_settings() {
  CollisionSettings s;
  s.activation_distance = 0.5;
  return s;
}

Eigen::VectorXd base_q(const RobotModel& robot, const Eigen::Vector3d& p, const Eigen::Vector3d& w =
                                                                              Eigen::Vector3d::Zero()) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.nq());
  for (int i = 0; i < 3; ++i) {
    q[i] = p[i];
    q[3 + i] = w[i];
  }
  return q;
}

TEST(SelfPairs, SphereSphereValuesWitnessesAndGradient) {
  Fixture f(test::two_link_robot(sphere_xml(0.1), sphere_xml(0.2)), nullptr, wide_settings());
  ASSERT_EQ(f.scene->num_constraints(), 1);
  const CollisionPair& pair = f.scene->pairs()[0];
  EXPECT_EQ(pair.kind, PairKind::kSelf);
  EXPECT_DOUBLE_EQ(pair.required_distance, 1e-3);
  for (const double slide : {0.5, 0.25}) {
    Eigen::VectorXd q = base_q(f.scene->robot(), {0.3, -0.2, 0.1});
    q[6] = slide;
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g = f.g(q, &dg);
    const double phi = slide - 0.3;
    EXPECT_NEAR(g[0], phi - 1e-3, kEpa) << slide;
    const PairWitness& w = f.evaluator->witnesses()[0];
    EXPECT_TRUE(w.active);
    // EPA's witness points are accurate to ~1e-5 m, so the normal of the overlap to ~1e-3.
    EXPECT_TRUE(w.normal_W.isApprox(-Eigen::Vector3d::UnitX(), 1e-3)) << w.normal_W.transpose();
    expect_on_normal_line(w.p_WA, Eigen::Vector3d(0.4, -0.2, 0.1), w.normal_W);
    expect_on_normal_line(w.p_WB, Eigen::Vector3d(0.1 + slide, -0.2, 0.1), w.normal_W);
    // Only the slide separates them; the base moves both bodies.
    EXPECT_NEAR(dg(0, 6), 1.0, 1e-4);
    EXPECT_NEAR(dg.row(0).head<3>().norm(), 0.0, 1e-4);
    EXPECT_NEAR(f.exact(q)[0], phi, kEpa);
  }
}

TEST(SelfPairs, BoxBoxBothSigns) {
  Fixture f(test::two_link_robot(box_xml(0.2), box_xml(0.2)), nullptr, wide_settings());
  for (const double slide : {0.5, 0.15}) {
    Eigen::VectorXd q = base_q(f.scene->robot(), Eigen::Vector3d::Zero());
    q[6] = slide;
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g = f.g(q, &dg);
    EXPECT_NEAR(g[0], slide - 0.2 - 1e-3, kEpa) << slide;
    const PairWitness& w = f.evaluator->witnesses()[0];
    expect_on_normal_line(w.p_WA, Eigen::Vector3d(0.1, w.p_WA.y(), w.p_WA.z()), w.normal_W);
    EXPECT_TRUE(w.normal_W.isApprox(-Eigen::Vector3d::UnitX(), 3e-3));
    EXPECT_NEAR(dg(0, 6), 1.0, 1e-4);
  }
}

TEST(ObjectPairs, SphereLinkAgainstBoxObjectUsesTheExactSdf) {
  auto object = ObjectModel::from_primitive(Primitive::box({0.2, 0.2, 0.2}));
  Fixture f(test::single_link_robot(sphere_xml(0.05)), object, wide_settings());
  ASSERT_EQ(f.scene->num_constraints(), 1);
  EXPECT_EQ(f.scene->pairs()[0].kind, PairKind::kObject);
  EXPECT_DOUBLE_EQ(f.scene->pairs()[0].required_distance, -2e-3);  // fingertip link
  for (const double x : {0.3, 0.12}) {
    const Eigen::VectorXd q = base_q(f.scene->robot(), {x, 0.02, -0.01});
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g = f.g(q, &dg);
    const double phi = x - 0.1 - 0.05;
    EXPECT_NEAR(g[0], phi + 2e-3, 1e-12);
    const PairWitness& w = f.evaluator->witnesses()[0];
    EXPECT_TRUE(w.p_WA.isApprox(Eigen::Vector3d(x - 0.05, 0.02, -0.01), 1e-12));
    EXPECT_TRUE(w.p_WB.isApprox(Eigen::Vector3d(0.1, 0.02, -0.01), 1e-12));
    EXPECT_TRUE(w.normal_W.isApprox(Eigen::Vector3d::UnitX(), 1e-12));
    EXPECT_NEAR((dg.row(0).head<3>() - Eigen::RowVector3d(1, 0, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(dg.row(0).tail<3>().norm(), 0.0, 1e-12);  // a sphere's turn changes nothing
    EXPECT_NEAR(f.exact(q)[0], phi, 1e-12);
  }
}

TEST(ObjectPairs, BoxLinkAgainstSphereObjectUsesGjkEpa) {
  auto object = ObjectModel::from_primitive(Primitive::sphere(0.2));
  Fixture f(test::single_link_robot(box_xml(0.1)), object, wide_settings());
  for (const double x : {0.4, 0.22}) {
    const Eigen::VectorXd q = base_q(f.scene->robot(), {x, 0.0, 0.0});
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g = f.g(q, &dg);
    EXPECT_NEAR(g[0], x - 0.25 + 2e-3, kEpa) << x;
    const PairWitness& w = f.evaluator->witnesses()[0];
    expect_on_normal_line(w.p_WA, Eigen::Vector3d(x - 0.05, 0, 0), w.normal_W);
    expect_on_normal_line(w.p_WB, Eigen::Vector3d(0.2, 0, 0), w.normal_W);
    EXPECT_NEAR(dg(0, 0), 1.0, 1e-4);
    EXPECT_NEAR(f.exact(q)[0], x - 0.25, kEpa);
  }
}

TEST(ObjectPairs, CapsuleCapsuleParallelAndCrossed) {
  auto object = ObjectModel::from_primitive(Primitive::capsule(0.05, 0.2));
  Fixture f(test::single_link_robot(capsule_xml(0.05, 0.2)), object, wide_settings());
  ASSERT_EQ(f.scene->robot().link(0).collision_shapes[0].type, ShapeType::kCapsule);
  // Parallel axes 0.4 apart.
  EXPECT_NEAR(f.g(base_q(f.scene->robot(), {0.4, 0, 0}))[0], 0.3 + 2e-3, 1e-6);
  // Crossed: the link capsule turned onto the x axis, its near end 0.1 from the object's axis.
  const Eigen::Vector3d quarter_turn_y(0, std::numbers::pi / 2, 0);
  for (const double x : {0.4, 0.18}) {
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g = f.g(base_q(f.scene->robot(), {x, 0, 0}, quarter_turn_y), &dg);
    EXPECT_NEAR(g[0], x - 0.2 + 2e-3, kEpa) << x;
    const PairWitness& w = f.evaluator->witnesses()[0];
    expect_on_normal_line(w.p_WA, Eigen::Vector3d(x - 0.15, 0, 0), w.normal_W);
    expect_on_normal_line(w.p_WB, Eigen::Vector3d(0.05, 0, 0), w.normal_W);
    EXPECT_TRUE(w.normal_W.isApprox(Eigen::Vector3d::UnitX(), 3e-3));
    EXPECT_NEAR(dg(0, 0), 1.0, 1e-4);
  }
}

TEST(TablePairs, TiltedBoxAgainstThePlaneBothSigns) {
  CollisionSettings s = wide_settings();
  s.table = true;
  Fixture f(test::single_link_robot(box_xml(0.1)), nullptr, s);
  ASSERT_EQ(f.scene->num_constraints(), 1);  // a floating base: its root link is not exempt
  EXPECT_EQ(f.scene->pairs()[0].kind, PairKind::kTable);
  const Eigen::Vector3d tilt(std::numbers::pi / 4, 0, 0);
  for (const double z : {0.3, 0.05}) {
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g = f.g(base_q(f.scene->robot(), {0.2, 0.1, z}, tilt), &dg);
    const double phi = z - 0.05 * std::sqrt(2.0);
    EXPECT_NEAR(g[0], phi - 1e-3, 1e-12);
    EXPECT_NEAR(f.evaluator->witnesses()[0].p_WA.z(), phi, 1e-12);
    EXPECT_NEAR(dg(0, 2), 1.0, 1e-12);
    EXPECT_NEAR(dg(0, 0), 0.0, 1e-12);
    EXPECT_NEAR(f.exact(base_q(f.scene->robot(), {0.2, 0.1, z}, tilt))[0], phi, 1e-12);
  }
}

TEST(Activation, ValueIsContinuousAndGradientZeroBeyondTheCutOff) {
  CollisionSettings s;  // activation 0.03
  Fixture f(test::two_link_robot(sphere_xml(0.1), sphere_xml(0.1)), nullptr, s);
  Eigen::VectorXd q = base_q(f.scene->robot(), Eigen::Vector3d::Zero());
  const double limit = s.activation_distance - s.d_min;
  for (const double phi : {0.0299, 0.03, 0.0301, 0.05, 1.0}) {  // 1.0: culled by the AABBs
    q[6] = 0.2 + phi;
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g = f.g(q, &dg);
    EXPECT_NEAR(g[0], std::min(phi, s.activation_distance) - s.d_min, 1e-7) << phi;
    EXPECT_LE(g[0], limit + 1e-12);
    if (phi >= s.activation_distance) {
      EXPECT_FALSE(f.evaluator->witnesses()[0].active);
      EXPECT_EQ(dg.row(0).norm(), 0.0);
    } else {
      EXPECT_NEAR(dg(0, 6), 1.0, 1e-4);
    }
    EXPECT_NEAR(f.exact(q)[0], phi, 1e-7);  // no cut-off in the exact check
  }
}

TEST(Degenerate, TouchingPairReusesTheLastNormal) {
  Fixture f(test::two_link_robot(box_xml(0.2), box_xml(0.2)), nullptr, wide_settings());
  Eigen::VectorXd q = base_q(f.scene->robot(), Eigen::Vector3d::Zero());
  q[6] = 0.21;
  f.g(q);
  const Eigen::Vector3d before = f.evaluator->witnesses()[0].normal_W;
  q[6] = 0.2;  // faces exactly in contact: the witness points coincide
  Eigen::MatrixXd dg;
  const Eigen::VectorXd g = f.g(q, &dg);
  EXPECT_NEAR(g[0], -1e-3, kEpa);
  EXPECT_TRUE(f.evaluator->witnesses()[0].normal_W.allFinite());
  EXPECT_TRUE(f.evaluator->witnesses()[0].normal_W.isApprox(before, 1e-6));
  EXPECT_TRUE(dg.allFinite());
}

TEST(Pairs, BuiltinHandHasNoAdjacentOrIgnoredPairsAndFingertipsMaySink) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  auto object = ObjectModel::from_primitive(Primitive::sphere(0.04));
  CollisionScene scene(robot, object, Eigen::Isometry3d::Identity(), CollisionSettings{});
  int self = 0, with_object = 0;
  const int palm = robot->link_index("algr_rh_palm");
  const int thumb_base = robot->link_index("algr_rh_th_bs");
  for (const CollisionPair& p : scene.pairs()) {
    if (p.kind == PairKind::kSelf) {
      ++self;
      const Link& a = robot->link(p.link_a);
      const Link& b = robot->link(p.link_b);
      EXPECT_NE(a.rigid_body, b.rigid_body);
      // Not joined directly by a joint.
      if (a.parent_joint >= 0) {
        EXPECT_NE(robot->joint(a.parent_joint).parent_link, p.link_b);
      }
      if (b.parent_joint >= 0) {
        EXPECT_NE(robot->joint(b.parent_joint).parent_link, p.link_a);
      }
      EXPECT_FALSE((p.link_a == palm && p.link_b == thumb_base) ||
                   (p.link_a == thumb_base && p.link_b == palm));
    } else {
      ASSERT_EQ(p.kind, PairKind::kObject);
      ++with_object;
      bool fingertip = false;
      for (const Fingertip& tip : robot->fingertips()) fingertip |= tip.link == p.link_a;
      EXPECT_DOUBLE_EQ(p.required_distance, fingertip ? -2e-3 : 1e-3);
    }
  }
  EXPECT_EQ(self, static_cast<int>(robot->collision_pairs().size()));
  EXPECT_GT(self, 0);
  int links_with_geometry = 0;
  for (const Link& l : robot->links()) links_with_geometry += l.collision_shapes.empty() ? 0 : 1;
  EXPECT_EQ(with_object, links_with_geometry);
}

TEST(Pairs, ArmOnTableExemptsItsRootBodyAndFindsLinksBelowTheTable) {
  const RobotModelPtr robot = load_builtin_robot("fr3_allegro_rh");
  CollisionSettings s;
  s.table = true;
  auto scene = std::make_shared<CollisionScene>(robot, nullptr, Eigen::Isometry3d::Identity(), s);
  const int root_body = robot->link(0).rigid_body;
  int table_pairs = 0;
  for (const CollisionPair& p : scene->pairs()) {
    if (p.kind != PairKind::kTable) continue;
    ++table_pairs;
    EXPECT_NE(robot->link(p.link_a).rigid_body, root_body) << robot->link(p.link_a).name;
  }
  EXPECT_GT(table_pairs, 10);
  // At the nominal configuration the arm clears the table; folding the shoulder down sends
  // the hand below it, which the table pairs must report.
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  Eigen::VectorXd q = robot->nominal_q();
  Eigen::VectorXd phi(scene->num_constraints());
  forward_kinematics(*robot, kin, q);
  evaluator.exact_signed_distances(kin, phi);
  double lowest_nominal = 1e9;
  for (int k = 0; k < scene->num_constraints(); ++k) {
    if (scene->pairs()[static_cast<size_t>(k)].kind == PairKind::kTable) {
      lowest_nominal = std::min(lowest_nominal, phi[k]);
    }
  }
  EXPECT_GT(lowest_nominal, 0.0);
  // Pitching the shoulder forward and bending the elbow sends the hand below the table.
  double lowest = 1e9;
  for (const double shoulder : {1.0, 1.4, robot->q_upper()[1]}) {
    for (const double elbow : {-0.1, -1.0, -2.0}) {
      q = robot->nominal_q();
      q[1] = shoulder;
      q[3] = std::clamp(elbow, robot->q_lower()[3], robot->q_upper()[3]);
      Eigen::MatrixXd dg;
      const Eigen::VectorXd g = constraint_values(evaluator, kin, q, &dg);
      evaluator.exact_signed_distances(kin, phi);
      for (int k = 0; k < scene->num_constraints(); ++k) {
        const CollisionPair& p = scene->pairs()[static_cast<size_t>(k)];
        if (p.kind != PairKind::kTable) continue;
        lowest = std::min(lowest, phi[k]);
        EXPECT_NEAR(g[k], std::min(phi[k], s.activation_distance) - s.d_min, 1e-12);
      }
    }
  }
  EXPECT_LT(lowest, 0.0);
}

TEST(Settings, InvalidInputsAreRejected) {
  const RobotModelPtr robot = test::single_link_robot(sphere_xml(0.05));
  const auto make = [&](CollisionSettings s) {
    return CollisionScene(robot, nullptr, Eigen::Isometry3d::Identity(), s);
  };
  CollisionSettings s;
  s.d_min = -1e-3;
  EXPECT_THROW(make(s), InputError);
  s = {};
  s.d_pen = std::nan("");
  EXPECT_THROW(make(s), InputError);
  s = {};
  s.activation_distance = 5e-4;
  EXPECT_THROW(make(s), InputError);
  EXPECT_THROW(CollisionScene(nullptr, nullptr, Eigen::Isometry3d::Identity(), {}), InputError);
  Eigen::Isometry3d skewed = Eigen::Isometry3d::Identity();
  skewed.linear()(0, 1) = 0.5;
  EXPECT_THROW(CollisionScene(robot, nullptr, skewed, {}), InputError);
  EXPECT_THROW(CollisionEvaluator(nullptr), InputError);
  auto scene = std::make_shared<CollisionScene>(robot, nullptr, Eigen::Isometry3d::Identity(),
                                                CollisionSettings{});
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(evaluator.evaluate(kin, wrong, nullptr), InputError);
}

}  // namespace
}  // namespace frogger
