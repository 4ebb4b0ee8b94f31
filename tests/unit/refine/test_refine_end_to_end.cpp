// End to end: the trial loop (heuristic sampler + SLSQP) on allegro_rh around a sphere, a box
// and a cylinder. Every grasp the refiner calls feasible must pass a check written here from
// scratch: joint limits, |s| at the contact points with the analytic SDF, m·l* from a cold LP,
// and collisions with FCL directly on the exact geometry (collide() for pairs that must stay
// apart, sampled penetration depth for fingertip links, which may sink by d_pen).

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "metrics/min_weight_lp.hpp"
#include "metrics/wrench_matrix.hpp"
#include "object/primitive.hpp"
#include "refine/refiner.hpp"
#include "refine_test_support.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

std::shared_ptr<fcl::CollisionGeometryd> object_geometry(const Primitive& p) {
  switch (p.shape) {
    case PrimitiveShape::kSphere: return std::make_shared<fcl::Sphered>(p.radius);
    case PrimitiveShape::kBox: return std::make_shared<fcl::Boxd>(p.size);
    case PrimitiveShape::kCylinder: return std::make_shared<fcl::Cylinderd>(p.radius, p.length);
    default: return nullptr;
  }
}

// Points on a link shape's surface, in its geometry frame (spacing about 1.5 mm).
std::vector<Eigen::Vector3d> surface_points(const CollisionShape& shape) {
  std::vector<Eigen::Vector3d> points;
  constexpr int kSteps = 16;
  auto grid = [&](const Eigen::Vector3d& half) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign : {-1, 1}) {
        for (int a = 0; a <= kSteps; ++a) {
          for (int b = 0; b <= kSteps; ++b) {
            Eigen::Vector3d u;
            u[axis] = sign;
            u[(axis + 1) % 3] = -1.0 + 2.0 * a / kSteps;
            u[(axis + 2) % 3] = -1.0 + 2.0 * b / kSteps;
            points.push_back(half.cwiseProduct(u));
          }
        }
      }
    }
  };
  switch (shape.type) {
    case ShapeType::kBox: grid(shape.box_size / 2.0); break;
    case ShapeType::kSphere: {
      const int n = 800;  // Fibonacci sphere
      for (int k = 0; k < n; ++k) {
        const double z = 1.0 - 2.0 * (k + 0.5) / n;
        const double r = std::sqrt(1.0 - z * z);
        const double phi = k * 2.399963229728653;
        points.push_back(shape.radius * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z));
      }
      break;
    }
    case ShapeType::kCylinder:
    case ShapeType::kCapsule: {
      const double half_length = shape.length / 2.0;
      for (int k = 0; k < 64; ++k) {
        const double phi = 2.0 * M_PI * k / 64.0;
        const Eigen::Vector2d ring(std::cos(phi), std::sin(phi));
        for (int a = 0; a <= kSteps; ++a) {
          const double z = -half_length + 2.0 * half_length * a / kSteps;
          points.emplace_back(shape.radius * ring.x(), shape.radius * ring.y(), z);
          if (shape.type == ShapeType::kCylinder) {  // the caps
            const double r = shape.radius * a / kSteps;
            points.emplace_back(r * ring.x(), r * ring.y(), half_length);
            points.emplace_back(r * ring.x(), r * ring.y(), -half_length);
          }
        }
      }
      if (shape.type == ShapeType::kCapsule) {
        for (double end : {-half_length, half_length}) {
          for (int k = 0; k < 400; ++k) {
            const double z = 1.0 - 2.0 * (k + 0.5) / 400;
            const double r = std::sqrt(1.0 - z * z);
            const double phi = k * 2.399963229728653;
            points.push_back(Eigen::Vector3d(0, 0, end) +
                             shape.radius * Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z));
          }
        }
      }
      break;
    }
    case ShapeType::kConvexMesh:
      for (const Eigen::Vector3d& v : *shape.hull_vertices) points.push_back(v);
      break;
  }
  return points;
}

// The test's own verdict on a grasp the refiner reported feasible; returns what failed.
std::string independent_check(const RefineScene& scene, const RefineResult& result) {
  const RobotModel& robot = scene.robot();
  const RefineOptions& options = scene.options();
  const RefineTolerances& tol = options.tolerances;
  const Primitive& primitive = *scene.object().primitive();
  const Eigen::VectorXd& q = result.q;
  std::string failures;

  for (Eigen::Index j = 0; j < q.size(); ++j) {
    if (q[j] < robot.q_lower()[j] - tol.joint_limits || q[j] > robot.q_upper()[j] + tol.joint_limits) {
      failures += " joint " + std::to_string(j);
    }
  }

  KinematicsData kin(robot);
  kin.R_ref = result.R_ref;
  forward_kinematics(robot, kin, q);
  const Eigen::Isometry3d X_OW = scene.X_WO().inverse();
  const int nc = scene.num_contacts();
  Eigen::Matrix3Xd p_OC(3, nc), n_OC(3, nc);
  for (int i = 0; i < nc; ++i) {
    const Fingertip& tip = robot.fingertips()[static_cast<size_t>(i)];
    p_OC.col(i) = X_OW * point_position(kin, tip.link, tip.p_LC);
    if (std::abs(primitive_signed_distance(primitive, p_OC.col(i))) > tol.surface) {
      failures += " surface " + std::to_string(i);
    }
    SdfResult sdf;
    query_primitive(primitive, p_OC.col(i), HessianMethod::kNone, sdf);
    n_OC.col(i) = -sdf.gradient.normalized();
  }
  WrenchMatrixData wrench;
  compute_wrench_matrix(scene.pyramid(), p_OC, n_OC, false, wrench);
  MinWeightLp lp(scene.num_wrenches());
  const MinWeightResult& lp_result = lp.solve(wrench.W);
  if (lp_result.status != LpStatus::kOptimal ||
      scene.num_wrenches() * lp_result.l < options.min_normalized_min_weight - tol.min_weight) {
    failures += " min_weight";
  }

  // Collisions straight on FCL / the analytic SDF.
  const auto object_shape = object_geometry(primitive);
  std::vector<bool> is_fingertip(robot.links().size(), false);
  for (const Fingertip& tip : robot.fingertips()) is_fingertip[static_cast<size_t>(tip.link)] = true;
  const fcl::Transform3d X_WO = scene.X_WO();
  for (size_t link = 0; link < robot.links().size(); ++link) {
    for (const CollisionShape& shape : robot.links()[link].collision_shapes) {
      const Eigen::Isometry3d X_WG = kin.X_WL(static_cast<int>(link)) * shape.X_LG;
      if (is_fingertip[link]) {
        double deepest = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& p_G : surface_points(shape)) {
          deepest = std::min(deepest, primitive_signed_distance(primitive, X_OW * (X_WG * p_G)));
        }
        if (deepest < -options.fingertip_penetration - tol.collision) {
          failures += " fingertip-object " + robot.links()[link].name;
        }
        continue;
      }
      fcl::CollisionRequestd request;
      fcl::CollisionResultd collision;
      const fcl::CollisionObjectd a(shape.geometry, X_WG), b(object_shape, X_WO);
      if (fcl::collide(&a, &b, request, collision) > 0) {
        failures += " link-object " + robot.links()[link].name;
      }
    }
  }
  for (const auto& [link_a, link_b] : robot.collision_pairs()) {
    for (const CollisionShape& shape_a : robot.link(link_a).collision_shapes) {
      for (const CollisionShape& shape_b : robot.link(link_b).collision_shapes) {
        const fcl::CollisionObjectd a(shape_a.geometry, kin.X_WL(link_a) * shape_a.X_LG);
        const fcl::CollisionObjectd b(shape_b.geometry, kin.X_WL(link_b) * shape_b.X_LG);
        fcl::DistanceRequestd request;
        fcl::DistanceResultd distance;
        fcl::distance(&a, &b, request, distance);
        if (distance.min_distance < options.min_distance - tol.collision) {
          failures += " self " + robot.link(link_a).name + "/" + robot.link(link_b).name;
        }
      }
    }
  }
  return failures;
}

void run_object(const std::string& object_name) {
  RefineOptions options;
  options.trial_time_limit_s = 20.0;
  options.max_solves_per_trial = 30;
  const RefineScenePtr scene = test::make_scene("allegro_rh", object_name, options);
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  RefineWorkspace workspace(scene);
  SamplerWorkspace sampler_workspace(scene->robot());
  int converged = 0;
  std::vector<double> solve_times;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const TrialResult trial =
        run_trial(workspace, sampler, sampler_workspace, candidate_seed(1234, seed));
    solve_times.insert(solve_times.end(), trial.solve_times_s.begin(), trial.solve_times_s.end());
    if (!trial.feasible) continue;
    ++converged;
    EXPECT_EQ(independent_check(*scene, trial.result), "")
        << object_name << " seed " << seed << " failed the independent check";
    EXPECT_GE(trial.result.evaluation.normalized_min_weight, options.min_normalized_min_weight - 1e-5);
    EXPECT_GT(trial.result.evaluation.epsilon, 0.0);
    EXPECT_NEAR(trial.result.base.q_WB.norm(), 1.0, 1e-12);
  }
  EXPECT_GE(converged, 9) << object_name << ": " << converged << " of 10 trials converged";
  std::sort(solve_times.begin(), solve_times.end());
  if (!solve_times.empty()) {
    ::testing::Test::RecordProperty(object_name + "_median_solve_ms",
                   std::to_string(1e3 * solve_times[solve_times.size() / 2]));
  }
}

TEST(RefineEndToEnd, AllegroOnSphere) { run_object("analytic_sphere"); }
TEST(RefineEndToEnd, AllegroOnBox) { run_object("analytic_box"); }
TEST(RefineEndToEnd, AllegroOnCylinder) { run_object("analytic_cylinder"); }

TEST(RefineEndToEnd, ResultIsConsistentWithItsCheck) {
  const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_sphere");
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(scene->robot());
  std::mt19937_64 rng(5);
  const InitialGuess guess = sampler.sample(rng, sampler_workspace);
  RefineWorkspace workspace(scene);
  const RefineResult result = refine(workspace, guess.q, guess.base.q_WB.toRotationMatrix());
  EXPECT_GT(result.evaluations, 0);
  EXPECT_GT(result.point_evaluations, 0);
  EXPECT_FALSE(result.nlopt_status_name.empty());
  // The re-validation is reproducible.
  const GraspEvaluation again = workspace.validator().evaluate(result.q, result.R_ref);
  EXPECT_EQ(again.feasible, result.feasible());
  EXPECT_EQ(again.violations.surface, result.evaluation.violations.surface);
  EXPECT_EQ(again.normalized_min_weight, result.evaluation.normalized_min_weight);
  // The base pose agrees with q in its chart.
  KinematicsData kin(scene->robot());
  kin.R_ref = result.R_ref;
  forward_kinematics(scene->robot(), kin, result.q);
  EXPECT_TRUE(kin.R_WB.isApprox(result.base.q_WB.toRotationMatrix(), 1e-9));
  EXPECT_TRUE(kin.p_WB.isApprox(result.base.p_WB, 1e-12));
}

}  // namespace
}  // namespace frogger
