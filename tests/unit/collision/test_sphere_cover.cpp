// The sphere covers of the mesh-object path: containment of the shape, the stated bulge, the
// pruned query against a brute-force minimum over every leaf, and — through the evaluator —
// conservativeness against the exact check and gradients against central differences.

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "collision/collision_evaluator.hpp"
#include "collision/collision_scene.hpp"
#include "collision/shape_sampling.hpp"
#include "collision/sphere_cover.hpp"
#include "collision_test_support.hpp"
#include "object/builtin_objects.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

CollisionShape make_shape(ShapeType type, const Eigen::Vector3d& box_size, double radius,
                          double length) {
  CollisionShape shape;
  shape.type = type;
  shape.box_size = box_size;
  shape.radius = radius;
  shape.length = length;
  return shape;
}

// An irregular convex hull: a box with two corners cut off (vertices and outward triangles).
CollisionShape cut_box_hull() {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(std::vector<Eigen::Vector3d>{
      {-0.01, -0.015, -0.02}, {0.01, -0.015, -0.02}, {0.01, 0.015, -0.02}, {-0.01, 0.015, -0.02},
      {-0.01, -0.015, 0.02},  {0.004, -0.015, 0.02}, {-0.01, 0.015, 0.02}, {0.01, 0.015, 0.012},
      {0.01, -0.005, 0.02}});
  // Every outward face triangle of the point set, found by brute force (coplanar repeats are
  // harmless: only the face planes matter).
  std::vector<Eigen::Vector3i> triangles;
  const auto& v = *vertices;
  const int n = static_cast<int>(v.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        Eigen::Vector3d normal = (v[j] - v[i]).cross(v[k] - v[i]);
        if (normal.norm() < 1e-12) continue;
        int above = 0, below = 0;
        for (int m = 0; m < n; ++m) {
          const double side = normal.dot(v[m] - v[i]);
          above += side > 1e-12 ? 1 : 0;
          below += side < -1e-12 ? 1 : 0;
        }
        if (above == 0) triangles.emplace_back(i, j, k);
        if (below == 0) triangles.emplace_back(i, k, j);
      }
    }
  }
  CollisionShape shape = make_shape(ShapeType::kConvexMesh, Eigen::Vector3d::Zero(), 0.0, 0.0);
  shape.hull_vertices = vertices;
  shape.hull_triangles =
      std::make_shared<std::vector<Eigen::Vector3i>>(std::move(triangles));
  return shape;
}

std::vector<std::pair<std::string, CollisionShape>> shapes() {
  return {{"finger_box", make_shape(ShapeType::kBox, {0.0196, 0.0275, 0.054}, 0.0, 0.0)},
          {"flat_box", make_shape(ShapeType::kBox, {0.0408, 0.113, 0.003}, 0.0, 0.0)},
          {"cylinder", make_shape(ShapeType::kCylinder, Eigen::Vector3d::Zero(), 0.012, 0.0267)},
          {"capsule", make_shape(ShapeType::kCapsule, Eigen::Vector3d::Zero(), 0.015, 0.06)},
          {"hull", cut_box_hull()}};
}

std::vector<int> leaves_of(const SphereCover& cover) {
  std::vector<int> leaves;
  for (int i = 0; i < static_cast<int>(cover.nodes.size()); ++i) {
    if (cover.nodes[static_cast<size_t>(i)].is_leaf()) leaves.push_back(i);
  }
  return leaves;
}

TEST(SphereCover, LeavesContainTheShapeSurfaceWithinTheStatedBulge) {
  const SphereCoverSettings settings;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const auto& [name, shape] : shapes()) {
    const SphereCover cover = build_sphere_cover(shape, settings);
    const std::vector<int> leaves = leaves_of(cover);
    ASSERT_EQ(static_cast<int>(leaves.size()), cover.num_leaves) << name;
    ASSERT_GT(cover.num_leaves, 0) << name;
    EXPECT_LE(cover.bulge, settings.max_bulge + 1e-12) << name;
    // Every surface point (dense samples, plus random points projected on the surface through
    // the shape's own signed distance) lies in some leaf sphere.
    std::vector<Eigen::Vector3d> points = sample_shape_surface(shape, 1e-3, 120);
    const size_t num_surface_samples = points.size();
    // Random points just inside the surface (where the shape's signed distance is exact): the
    // surface point nearest to p is covered, so p is at most |sd(p)| outside a leaf.
    for (int i = 0; i < 200000 && points.size() < num_surface_samples + 1000; ++i) {
      const Eigen::Vector3d p = 0.04 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      const double sd = shape_signed_distance(shape, p);
      if (sd <= 0.0 && sd > -2e-4) points.push_back(p);
    }
    int checked = 0;
    for (const Eigen::Vector3d& p : points) {
      double nearest_leaf = std::numeric_limits<double>::infinity();
      for (const int leaf : leaves) {
        const SphereCoverNode& node = cover.nodes[static_cast<size_t>(leaf)];
        nearest_leaf = std::min(nearest_leaf, (p - node.center_G).norm() - node.radius);
      }
      const double allowed = std::max(0.0, -shape_signed_distance(shape, p)) + 1e-12;
      EXPECT_LE(nearest_leaf, allowed) << name << " point " << p.transpose();
      ++checked;
    }
    EXPECT_GT(checked, 100) << name;
    // No leaf reaches farther from the shape than the bulge (random directions, not the
    // builder's fixed set).
    for (const int leaf : leaves) {
      const SphereCoverNode& node = cover.nodes[static_cast<size_t>(leaf)];
      for (int i = 0; i < 20; ++i) {
        const Eigen::Vector3d u = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
        EXPECT_LE(shape_signed_distance(shape, node.center_G + node.radius * u),
                  cover.bulge + 2e-4)
            << name;
      }
    }
    std::printf("%s: %d leaves, %zu nodes, bulge %.2f mm\n", name.c_str(), cover.num_leaves,
                cover.nodes.size(), 1e3 * cover.bulge);
  }
}

TEST(SphereCover, EveryNodeContainsTheLeavesBelowIt) {
  for (const auto& [name, shape] : shapes()) {
    const SphereCover cover = build_sphere_cover(shape, SphereCoverSettings{});
    // Walk the depth-first array: node i's subtree is [i, end) where end is the next node not
    // below it; check each leaf against every ancestor on its path.
    std::vector<int> subtree_end(cover.nodes.size(), 0);
    const std::function<int(int)> mark = [&](int i) -> int {
      const SphereCoverNode& node = cover.nodes[static_cast<size_t>(i)];
      int end = i + 1;
      if (!node.is_leaf()) {
        EXPECT_EQ(mark(i + 1), node.second_child) << name;  // first subtree ends at the second
        end = mark(node.second_child);
      }
      subtree_end[static_cast<size_t>(i)] = end;
      return end;
    };
    ASSERT_EQ(mark(0), static_cast<int>(cover.nodes.size())) << name;
    for (size_t i = 0; i < cover.nodes.size(); ++i) {
      for (int j = static_cast<int>(i); j < subtree_end[i]; ++j) {
        const SphereCoverNode& inner = cover.nodes[static_cast<size_t>(j)];
        if (!inner.is_leaf()) continue;  // a node bounds its leaves, not its children's spheres
        EXPECT_LE((inner.center_G - cover.nodes[i].center_G).norm() + inner.radius,
                  cover.nodes[i].radius + 1e-12)
            << name;
      }
    }
  }
}

TEST(SphereCover, PrunedQueryEqualsTheMinimumOverAllLeaves) {
  const auto object = load_builtin_object("cylinder");  // a mesh
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int below = 0, saved = 0;
  for (const auto& [name, shape] : shapes()) {
    const SphereCover cover = build_sphere_cover(shape, SphereCoverSettings{});
    const std::vector<int> leaves = leaves_of(cover);
    for (int trial = 0; trial < 12; ++trial) {
      Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
      X_OG.linear() = Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng))
                          .normalized()
                          .toRotationMatrix();
      // Around the surface: from 2 cm inside the bounding box to 4 cm outside it.
      const Eigen::Vector3d direction = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
      X_OG.translation() = (0.04 + 0.05 * unit(rng)) * direction;
      double brute = std::numeric_limits<double>::infinity();
      for (const int leaf : leaves) {
        const SphereCoverNode& node = cover.nodes[static_cast<size_t>(leaf)];
        brute = std::min(brute, object->signed_distance(X_OG * node.center_G) - node.radius);
      }
      const double cutoff = 0.03;
      const SphereCoverHit hit = query_sphere_cover(cover, X_OG, *object, cutoff);
      if (brute < cutoff) {
        ++below;
        ASSERT_GE(hit.leaf, 0) << name;
        EXPECT_NEAR(hit.phi, brute, 1e-12) << name << " trial " << trial;
        EXPECT_NEAR(hit.sdf.distance - hit.radius, hit.phi, 1e-12);
        saved += cover.num_leaves - hit.sdf_queries;
      } else {
        EXPECT_EQ(hit.leaf, -1) << name;
        EXPECT_TRUE(std::isinf(hit.phi));
      }
      // Coarse beyond 1 cm: exact below it, a lower bound of at least 1 cm above it.
      const double coarse_above = 0.01;
      const SphereCoverHit coarse = query_sphere_cover(cover, X_OG, *object, cutoff, coarse_above);
      EXPECT_LE(coarse.sdf_queries, hit.sdf_queries) << name;
      if (brute < coarse_above) {
        EXPECT_NEAR(coarse.phi, brute, 1e-12) << name << " trial " << trial;
      } else if (brute < cutoff) {
        EXPECT_LE(coarse.phi, brute + 1e-12) << name << " trial " << trial;
        EXPECT_GE(coarse.phi, coarse_above - 1e-12) << name << " trial " << trial;
      }
    }
  }
  EXPECT_GT(below, 15);
  EXPECT_GT(saved, 0);  // the pruning does prune
}

// Through the evaluator on mesh objects: the solver's value never exceeds the exact one (it
// is conservative) and is within the bulge of it; the exact check is unchanged.
TEST(MeshCover, EvaluateIsConservativeAndWithinTheBulgeOfTheExactCheck) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  const CollisionSettings settings;
  for (const char* name : {"box", "cylinder"}) {
    const auto object = load_builtin_object(name);
    auto scene = std::make_shared<CollisionScene>(robot, object, Eigen::Isometry3d::Identity(),
                                                  settings);
    ASSERT_TRUE(scene->object_is_mesh());
    ASSERT_GT(scene->max_cover_bulge(), 0.0);
    CollisionEvaluator evaluator(scene);
    KinematicsData kin(*robot);
    std::mt19937 rng(71);
    std::uniform_real_distribution<double> offset(-0.004, 0.01);
    int separated = 0, overlapping = 0;
    for (int trial = 0; trial < 12; ++trial) {
      const Eigen::VectorXd q =
          test::configuration_near_object(*robot, *object, kin, rng, trial % 4, offset(rng));
      const Eigen::VectorXd g = test::constraint_values(evaluator, kin, q);
      Eigen::VectorXd phi(scene->num_constraints());
      evaluator.exact_signed_distances(kin, phi);
      for (int k = 0; k < scene->num_constraints(); ++k) {
        const CollisionPair& pair = scene->pairs()[static_cast<size_t>(k)];
        if (pair.kind != PairKind::kObject) continue;
        const double solver = g[k] + pair.required_distance;  // min(φ_cover, activation)
        const double exact = std::min(phi[k], settings.activation_distance);
        const std::string where = std::string(name) + " trial " + std::to_string(trial) +
                                  " link " + robot->link(pair.link_a).name;
        if (phi[k] > 0.0) {
          ++separated;
          // FCL's BVH distance and our SDF agree to rounding on the same mesh (the check
          // reports a lower bound instead for shapes >= 1 cm away: no upper bound there).
          if (phi[k] < 0.01) {
            EXPECT_LE(solver, exact + 1e-9) << where;
          }
          // Within the bulge where the cover is resolved fully; coarser (still below) beyond.
          // Beyond, the value is the leaf minimum when that is below cover_detail_distance (it
          // can be, by up to the bulge, while the exact distance is above), else at least
          // cover_detail_distance (query_sphere_cover's contract).
          if (exact < settings.cover_detail_distance) {
            EXPECT_GE(solver, exact - scene->max_cover_bulge() - 1e-9) << where;
          } else {
            EXPECT_GE(solver, std::min(settings.cover_detail_distance, exact - scene->max_cover_bulge()) - 1e-9)
                << where;
          }
        } else {
          ++overlapping;
          EXPECT_LT(solver, 0.0) << where;  // the solver sees every real overlap
        }
      }
    }
    EXPECT_GT(separated, 20) << name;
    EXPECT_GT(overlapping, 0) << name;
  }
}

TEST(MeshCover, GradientsMatchCentralDifferences) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  const auto object = load_builtin_object("box");
  auto scene = std::make_shared<CollisionScene>(robot, object, Eigen::Isometry3d::Identity(),
                                                CollisionSettings{});
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> offset(-0.003, 0.008);
  const double h = 1e-6;
  int compared = 0, candidates = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::VectorXd q =
        test::configuration_near_object(*robot, *object, kin, rng, trial % 4, offset(rng));
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g0 = test::constraint_values(evaluator, kin, q, &dg);
    const std::vector<PairWitness> witnesses = evaluator.witnesses();
    for (int j = 0; j < robot->nq(); ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Eigen::VectorXd gp = test::constraint_values(evaluator, kin, qp);
      const Eigen::VectorXd gm = test::constraint_values(evaluator, kin, qm);
      for (int k = 0; k < g0.size(); ++k) {
        const auto& pair = scene->pairs()[static_cast<size_t>(k)];
        if (pair.kind != PairKind::kObject || !witnesses[static_cast<size_t>(k)].active) continue;
        ++candidates;
        const double forward = (gp[k] - g0[k]) / h, backward = (g0[k] - gm[k]) / h;
        // A switch of the deciding leaf or of the closest mesh feature is a kink.
        if (std::abs(forward - backward) > 1e-3 * std::max(1.0, std::abs(forward))) continue;
        ++compared;
        const double central = 0.5 * (forward + backward);
        EXPECT_NEAR(dg(k, j), central, 1e-4 * std::max(1.0, std::abs(central)))
            << "trial " << trial << " pair " << k << " coordinate " << j;
      }
    }
  }
  EXPECT_GT(compared, candidates / 2);
  EXPECT_GT(compared, 100);
}

}  // namespace
}  // namespace frogger
