// The solver's broadphase bounds (bounding_sphere.hpp, CollisionEvaluator::evaluate): every
// bounding sphere contains its shape, the sphere-gap and sphere-to-box bounds never exceed the
// exact distance (FCL's GJK on the real shapes, an independent path), and evaluate() never
// drops a pair whose exact distance (exact_signed_distances) is within the activation distance.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "collision/bounding_sphere.hpp"
#include "collision/collision_evaluator.hpp"
#include "collision/collision_scene.hpp"
#include "collision/shape_sampling.hpp"
#include "collision_test_support.hpp"
#include "object/builtin_objects.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

std::vector<const CollisionShape*> shapes_of(const RobotModel& robot) {
  std::vector<const CollisionShape*> shapes;
  for (const Link& link : robot.links()) {
    for (const CollisionShape& shape : link.collision_shapes) shapes.push_back(&shape);
  }
  return shapes;
}

Eigen::Isometry3d random_pose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng)).normalized())
                   .toRotationMatrix();
  X.translation() = spread * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  return X;
}

fcl::Transform3d to_fcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = X.linear();
  t.translation() = X.translation();
  return t;
}

TEST(BoundingSphere, ContainsEveryShapeOfTheHandAndTheArm) {
  for (const std::string name : {"allegro_rh", "fr3_allegro_rh"}) {
    const RobotModelPtr robot = load_builtin_robot(name);
    int checked = 0;
    for (const CollisionShape* shape : shapes_of(*robot)) {
      const BoundingSphere sphere = bounding_sphere(*shape);
      ASSERT_TRUE(std::isfinite(sphere.radius)) << name << " " << shape->name;
      // Dense surface points (0.5 mm apart) and, for hulls, every vertex.
      std::vector<Eigen::Vector3d> points = sample_shape_surface(*shape, 5e-4, 200);
      if (shape->hull_vertices) points.insert(points.end(), shape->hull_vertices->begin(), shape->hull_vertices->end());
      ASSERT_FALSE(points.empty());
      for (const Eigen::Vector3d& p : points) {
        EXPECT_LE((p - sphere.center_G).norm(), sphere.radius) << name << " " << to_string(shape->type);
        ++checked;
      }
      // Tight enough to be worth it: no more than the bounding box's own sphere.
      const fcl::AABBd& box = shape->geometry->aabb_local;
      EXPECT_LE(sphere.radius, 0.5 * (box.max_ - box.min_).norm() + 1e-9) << name;
    }
    EXPECT_GT(checked, 1000) << name;
  }
}

TEST(BoundingSphere, GapsNeverExceedTheExactDistance) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  const std::vector<const CollisionShape*> shapes = shapes_of(*robot);
  std::mt19937 rng(2027);
  std::uniform_int_distribution<size_t> pick(0, shapes.size() - 1);
  fcl::DistanceRequestd request(true, false, 0.0, 0.0, 1e-10, fcl::GST_INDEP);
  int separated = 0, tight = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const CollisionShape& a = *shapes[pick(rng)];
    const CollisionShape& b = *shapes[pick(rng)];
    const Eigen::Isometry3d X_WA = random_pose(rng, 0.05), X_WB = random_pose(rng, 0.05);
    fcl::DistanceResultd result;
    fcl::distance(a.geometry.get(), to_fcl(X_WA), b.geometry.get(), to_fcl(X_WB), request, result);
    if (result.min_distance <= 0.0) continue;  // the solver only prunes separated shapes
    ++separated;
    const BoundingSphere sa = bounding_sphere(a), sb = bounding_sphere(b);
    const double bound = sphere_sphere_lower_bound(X_WA * sa.center_G, sa.radius, X_WB * sb.center_G, sb.radius);
    EXPECT_LE(bound, result.min_distance + 1e-9) << to_string(a.type) << " vs " << to_string(b.type);
    if (bound > 0.5 * result.min_distance) ++tight;
    // Sphere to box: b's world AABB (from its 8 local box corners) as the "object".
    const fcl::AABBd& box = b.geometry->aabb_local;
    Eigen::Vector3d lower = Eigen::Vector3d::Constant(1e9), upper = -lower;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? box.max_.x() : box.min_.x(), (c & 2) ? box.max_.y() : box.min_.y(),
                                   (c & 4) ? box.max_.z() : box.min_.z());
      lower = lower.cwiseMin(X_WB * corner);
      upper = upper.cwiseMax(X_WB * corner);
    }
    const double box_bound = point_box_distance(X_WA * sa.center_G, lower, upper) - sa.radius;
    EXPECT_LE(box_bound, result.min_distance + 1e-9) << to_string(a.type) << " vs box of " << to_string(b.type);
  }
  EXPECT_GT(separated, 1000);
  EXPECT_GT(tight, 100);  // the bound is informative, not trivially negative
}

TEST(PointBoxDistance, MatchesTheNearestOfDenseBoxPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d lower(-0.01, -0.02, -0.03), upper(0.02, 0.01, 0.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d p = 0.06 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    double nearest = 1e9;
    for (int i = 0; i <= 30; ++i)
      for (int j = 0; j <= 30; ++j)
        for (int k = 0; k <= 30; ++k) {
          const Eigen::Vector3d t(i / 30.0, j / 30.0, k / 30.0);
          nearest = std::min(nearest, (p - (lower + t.cwiseProduct(upper - lower))).norm());
        }
    const double d = point_box_distance(p, lower, upper);
    EXPECT_LE(d, nearest + 1e-12);
    EXPECT_GE(d, nearest - 0.03 * std::sqrt(3.0) / 30.0);  // the grid's spacing
  }
}

// Oracle at the pair level: random hand configurations from touching to beyond the activation
// distance; every pair whose exact distance is below the activation distance must be active
// in evaluate() with the exact value.
TEST(Broadphase, NeverDropsAPairWithinTheActivationDistance) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  for (const std::string object_name : {"analytic_box", "analytic_sphere", "analytic_cylinder"}) {
    const auto object = load_builtin_object(object_name);
    const CollisionSettings settings;
    auto scene = std::make_shared<CollisionScene>(robot, object, Eigen::Isometry3d::Identity(), settings);
    CollisionEvaluator evaluator(scene);
    KinematicsData kin(*robot);
    std::mt19937 rng(911);
    std::uniform_real_distribution<double> offset(0.0, 0.04);
    int within = 0, skipped_queries = 0;
    for (int trial = 0; trial < 24; ++trial) {
      const Eigen::VectorXd q = test::configuration_near_object(*robot, *object, kin, rng, trial % 4, offset(rng));
      const Eigen::VectorXd g = test::constraint_values(evaluator, kin, q);
      Eigen::VectorXd phi(scene->num_constraints());
      evaluator.exact_signed_distances(kin, phi);
      int all_shape_pairs = 0;
      for (int k = 0; k < scene->num_constraints(); ++k) {
        const CollisionPair& pair = scene->pairs()[static_cast<size_t>(k)];
        const auto [fa, la] = scene->link_shape_range(pair.link_a);
        const auto [fb, lb] = pair.kind == PairKind::kSelf ? scene->link_shape_range(pair.link_b)
                                                           : std::pair<int, int>{0, 1};
        all_shape_pairs += (la - fa) * (lb - fb);
        if (phi[k] >= settings.activation_distance - 1e-6) continue;
        ++within;
        const PairWitness& w = evaluator.witnesses()[static_cast<size_t>(k)];
        EXPECT_TRUE(w.active) << object_name << " trial " << trial << " pair " << k << " phi " << phi[k];
        EXPECT_NEAR(g[k], phi[k] - pair.required_distance, 1e-6) << object_name << " pair " << k;
      }
      skipped_queries += all_shape_pairs - evaluator.last_narrowphase_queries();
    }
    EXPECT_GT(within, 50) << object_name;
    EXPECT_GT(skipped_queries, 0) << object_name;
  }
}

}  // namespace
}  // namespace frogger
