// The Allegro hand around sphere, box and mesh objects: gradients of g against central finite
// differences, and the exact signed distances against a brute-force oracle (dense samples on
// the link shapes against the object SDF).

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "collision/collision_evaluator.hpp"
#include "collision/collision_scene.hpp"
#include "collision/shape_sampling.hpp"
#include "collision_test_support.hpp"
#include "object/builtin_objects.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

struct ObjectCase {
  std::string name;
  std::shared_ptr<const ObjectModel> object;
};

std::vector<ObjectCase> objects() {
  return {{"analytic_sphere", load_builtin_object("analytic_sphere")},
          {"analytic_box", load_builtin_object("analytic_box")},
          {"mesh_cylinder", load_builtin_object("cylinder")}};
}

class HandCollision : public ::testing::TestWithParam<int> {};

TEST_P(HandCollision, GradientsMatchCentralDifferences) {
  const ObjectCase c = objects()[static_cast<size_t>(GetParam())];
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  auto scene = std::make_shared<CollisionScene>(robot, c.object, Eigen::Isometry3d::Identity(),
                                                CollisionSettings{});
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  std::mt19937 rng(7 + static_cast<unsigned>(GetParam()));
  std::uniform_real_distribution<double> offset(-0.004, 0.008);
  const double h = 1e-5;
  int compared = 0, candidates = 0, self_compared = 0, overlapping_rows = 0;
  double worst_apart = 0.0, worst_overlap = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    const Eigen::VectorXd q = test::configuration_near_object(*robot, *c.object, kin, rng,
                                                              trial % 4, offset(rng));
    Eigen::MatrixXd dg;
    const Eigen::VectorXd g0 = test::constraint_values(evaluator, kin, q, &dg);
    const std::vector<PairWitness> witnesses = evaluator.witnesses();
    Eigen::MatrixXd g_plus(g0.size(), robot->nq()), g_minus(g0.size(), robot->nq());
    for (int j = 0; j < robot->nq(); ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      g_plus.col(j) = test::constraint_values(evaluator, kin, qp);
      g_minus.col(j) = test::constraint_values(evaluator, kin, qm);
    }
    for (int k = 0; k < g0.size(); ++k) {
      // Every row is compared, whatever the implementation's witness says: a pair it wrongly
      // calls inactive (zero gradient) while g moves is caught by the differences.
      const double phi = witnesses[static_cast<size_t>(k)].distance;
      const bool overlapping = phi < 0.0;
      // Deep overlaps (beyond what a refinement ever starts from) only need a push-out.
      if (phi < -0.01) continue;
      Eigen::RowVectorXd fd_row(robot->nq()), forward_row(robot->nq()), backward_row(robot->nq());
      std::vector<bool> smooth(static_cast<size_t>(robot->nq()), false);
      for (int j = 0; j < robot->nq(); ++j) {
        ++candidates;
        const double forward = (g_plus(k, j) - g0[k]) / h;
        const double backward = (g0[k] - g_minus(k, j)) / h;
        forward_row[j] = forward;
        backward_row[j] = backward;
        fd_row[j] = 0.5 * (forward + backward);
        // A switch of the witness feature (or of the deciding shape) makes a kink.
        smooth[static_cast<size_t>(j)] = std::abs(forward - backward) <= 1e-3 * std::max(1.0, std::abs(forward));
      }
      const std::string where = c.name + " trial " + std::to_string(trial) + " pair " + std::to_string(k) + " (" +
                                to_string(scene->pairs()[static_cast<size_t>(k)].kind) + ") phi " + std::to_string(phi);
      if (!witnesses[static_cast<size_t>(k)].active) {
        EXPECT_EQ(dg.row(k).norm(), 0.0) << where;
      }
      if (overlapping) {
        // Overlapping, the value is FCL collide()'s depth (MPR / dedicated routines) or the
        // sampled SDF estimate, whose normals are accurate to ~2e-3 only: the gradient must be
        // the push-out direction — the analytic row within 25 % of the differenced one over the
        // smooth coordinates (measured: at most 9 %; a zero or sign-flipped gradient is 100 %
        // or 200 % off).
        Eigen::RowVectorXd a_smooth = dg.row(k), f_smooth = fd_row;
        for (int j = 0; j < robot->nq(); ++j) {
          if (!smooth[static_cast<size_t>(j)]) a_smooth[j] = f_smooth[j] = 0.0;
        }
        if (f_smooth.norm() < 1e-6) continue;  // nothing moves it here
        compared += static_cast<int>(std::count(smooth.begin(), smooth.end(), true));
        ++overlapping_rows;
        worst_overlap = std::max(worst_overlap, (a_smooth - f_smooth).norm() / f_smooth.norm());
        EXPECT_LE((a_smooth - f_smooth).norm(), 0.25 * f_smooth.norm()) << where;
        continue;
      }
      for (int j = 0; j < robot->nq(); ++j) {
        if (!smooth[static_cast<size_t>(j)]) continue;
        ++compared;
        if (scene->pairs()[static_cast<size_t>(k)].kind == PairKind::kSelf) ++self_compared;
        // Apart, the value is an exact distance and its gradient exact: errors are ~1e-8 but for
        // GJK's ~3e-6 on pairs a few micrometres apart. A kink below the smoothness threshold
        // (adjacent facets of a mesh cylinder differ by a few degrees: forward and backward
        // differences 2 % apart were seen) has no derivative to match: there the analytic
        // value must lie between the one-sided differences (a subgradient). Where they agree
        // to the tolerance this is the central-difference check itself.
        const double tolerance = 1e-5 + 1e-4 * std::abs(fd_row[j]);
        const double low = std::min(forward_row[j], backward_row[j]) - tolerance;
        const double high = std::max(forward_row[j], backward_row[j]) + tolerance;
        const double error = dg(k, j) < low ? low - dg(k, j) : (dg(k, j) > high ? dg(k, j) - high : 0.0);
        worst_apart = std::max(worst_apart, std::abs(dg(k, j) - fd_row[j]));
        EXPECT_EQ(error, 0.0) << where << " coordinate " << j << ": analytic " << dg(k, j) << ", forward "
                              << forward_row[j] << ", backward " << backward_row[j];
      }
    }
  }
  // The comparisons must not be vacuous.
  EXPECT_GT(compared, candidates / 2) << c.name;
  EXPECT_GT(compared, 100) << c.name;
  EXPECT_GT(overlapping_rows, 0) << c.name;
  RecordProperty("compared", compared);
  std::printf("%s: %d of %d gradient entries compared (%d self, %d overlapping rows); worst error apart %.2e, "
              "overlapping %.3f relative\n",
              c.name.c_str(), compared, candidates, self_compared, overlapping_rows, worst_apart, worst_overlap);
}

TEST_P(HandCollision, ExactSignedDistancesAgreeWithBruteForce) {
  const ObjectCase c = objects()[static_cast<size_t>(GetParam())];
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  auto scene = std::make_shared<CollisionScene>(robot, c.object, Eigen::Isometry3d::Identity(),
                                                CollisionSettings{});
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  std::mt19937 rng(101 + static_cast<unsigned>(GetParam()));
  std::uniform_real_distribution<double> offset(-0.006, 0.01);
  constexpr double kSpacing = 1e-3;
  // Samples ≤ ~1 mm apart: the sampled minimum exceeds the true one by at most about that.
  constexpr double kSamplingError = 1.5e-3;
  std::vector<std::vector<Eigen::Vector3d>> samples;
  for (const ShapeCollisionData& s : scene->shapes()) {
    samples.push_back(sample_shape_surface(*s.shape, kSpacing, 60));
  }
  int overlaps = 0, separated = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = test::configuration_near_object(*robot, *c.object, kin, rng,
                                                              trial % 4, offset(rng));
    forward_kinematics(*robot, kin, q);
    Eigen::VectorXd phi(scene->num_constraints());
    evaluator.exact_signed_distances(kin, phi);
    for (int k = 0; k < scene->num_constraints(); ++k) {
      const CollisionPair& pair = scene->pairs()[static_cast<size_t>(k)];
      if (pair.kind != PairKind::kObject) continue;
      const auto [first, last] = scene->link_shape_range(pair.link_a);
      double brute = std::numeric_limits<double>::infinity();
      const Eigen::Isometry3d X_WL = kin.X_WL(pair.link_a);
      for (int s = first; s < last; ++s) {
        const Eigen::Isometry3d X_WG = X_WL * scene->shapes()[static_cast<size_t>(s)].shape->X_LG;
        for (const Eigen::Vector3d& p_G : samples[static_cast<size_t>(s)]) {
          brute = std::min(brute, c.object->signed_distance(X_WG * p_G));
        }
      }
      const std::string where = c.name + " trial " + std::to_string(trial) + " link " +
                                robot->link(pair.link_a).name;
      if (brute > kSamplingError) {
        ++separated;
        // Apart: exact, so at most the sampled minimum and within the sampling error of it —
        // except on mesh objects for shapes ≥ 1 cm away, which report a lower bound ≥ 1 cm.
        EXPECT_LE(phi[k], brute + 1e-6) << where;
        if (scene->object_is_mesh() && phi[k] >= 0.01) continue;
        EXPECT_GE(phi[k], brute - kSamplingError) << where;
      } else if (brute < -kSamplingError) {
        ++overlaps;
        EXPECT_LT(phi[k], 0.0) << where;  // a sample is inside: they intersect
      }
      if (phi[k] < -kSamplingError) {
        EXPECT_LT(brute, 0.0) << where;
      }
    }
  }
  EXPECT_GT(overlaps, 0) << c.name;
  EXPECT_GT(separated, 0) << c.name;
}

TEST_P(HandCollision, EvaluateAgreesWithTheExactCheckWhereItIsExact) {
  const ObjectCase c = objects()[static_cast<size_t>(GetParam())];
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  const CollisionSettings settings;
  auto scene = std::make_shared<CollisionScene>(robot, c.object, Eigen::Isometry3d::Identity(),
                                                settings);
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  std::mt19937 rng(55 + static_cast<unsigned>(GetParam()));
  std::uniform_real_distribution<double> offset(-0.004, 0.01);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = test::configuration_near_object(*robot, *c.object, kin, rng,
                                                              trial % 4, offset(rng));
    const Eigen::VectorXd g = test::constraint_values(evaluator, kin, q);
    Eigen::VectorXd phi(scene->num_constraints());
    evaluator.exact_signed_distances(kin, phi);
    for (int k = 0; k < scene->num_constraints(); ++k) {
      const CollisionPair& pair = scene->pairs()[static_cast<size_t>(k)];
      const double expected = std::min(phi[k], settings.activation_distance) - pair.required_distance;
      const bool mesh_object = scene->object_is_mesh() && pair.kind == PairKind::kObject;
      if (mesh_object && phi[k] <= 0.0) {
        EXPECT_LE(g[k], -pair.required_distance + 1e-12);  // reported as overlapping
      } else if (mesh_object) {
        // Sphere covers (test_sphere_cover): never above the exact value, within the bulge of
        // it while closer than cover_detail_distance. (The check reports a lower bound for
        // shapes ≥ 1 cm away: nothing to compare there.)
        if (phi[k] >= 0.01) continue;
        EXPECT_LE(g[k], expected + 1e-9) << c.name << " trial " << trial << " pair " << k;
        if (phi[k] < settings.cover_detail_distance) {
          EXPECT_GE(g[k], expected - scene->max_cover_bulge() - 1e-9) << c.name << " pair " << k;
        }
      } else {
        EXPECT_NEAR(g[k], expected, 1e-6) << c.name << " trial " << trial << " pair " << k;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Objects, HandCollision, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return objects()[static_cast<size_t>(param_info.param)].name;
                         });

}  // namespace
}  // namespace frogger
