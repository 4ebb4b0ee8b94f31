// Self pairs proven never within a cutoff (self_pair_reach.hpp), against an independent oracle:
// dense sampling of joint space (uniform, and coordinates pinned at their limits) with the
// solver's exact convex distances (our GJK, FCL collide() when overlapping) on every shape pair,
// the activation distance set far beyond the cutoff so nothing is culled. A proven pair must
// never come within the cutoff at any sample; the proof must not be vacuous; the scene and
// the solver must give the same rows with and without the pruning.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "collision/collision_evaluator.hpp"
#include "collision/collision_scene.hpp"
#include "collision/self_pair_reach.hpp"
#include "collision_test_support.hpp"
#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

// A joint configuration inside the limits: each coordinate uniform, or at a limit (1 in 5 each).
Eigen::VectorXd random_configuration(const RobotModel& robot, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.nq());
  for (int i = robot.num_base_coordinates(); i < robot.nq(); ++i) {
    const double u = unit(rng);
    const double lo = robot.q_lower()[i], hi = robot.q_upper()[i];
    q[i] = u < 0.2 ? lo : u < 0.4 ? hi : lo + unit(rng) * (hi - lo);
  }
  return q;
}

// Smallest sampled distance of every self pair (m), on a scene that culls nothing.
std::vector<double> sampled_minimum_distances(const RobotModelPtr& robot, int samples, std::uint64_t seed) {
  CollisionSettings settings;
  settings.activation_distance = 10.0;
  settings.prune_far_self_pairs = false;
  auto scene = std::make_shared<CollisionScene>(robot, nullptr, Eigen::Isometry3d::Identity(), settings);
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  std::mt19937_64 rng(seed);
  std::vector<double> minimum(robot->collision_pairs().size(), std::numeric_limits<double>::infinity());
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd g = test::constraint_values(evaluator, kin, random_configuration(*robot, rng));
    for (size_t k = 0; k < minimum.size(); ++k) {
      const double phi = g[static_cast<Eigen::Index>(k)] + scene->pairs()[k].required_distance;
      minimum[k] = std::min(minimum[k], phi);
    }
  }
  return minimum;
}

void check_robot(const std::string& name, int samples) {
  const RobotModelPtr robot = load_builtin_robot(name);
  SelfPairReachSettings settings;  // cutoff 0.03 m, the default activation distance
  const auto start = std::chrono::steady_clock::now();
  const std::vector<bool> far = self_pairs_never_within(*robot, settings);
  const double proof_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(far.size(), robot->collision_pairs().size());
  const std::vector<double> minimum = sampled_minimum_distances(robot, samples, 17);
  int proven = 0, close = 0, unproven_far = 0;
  for (size_t k = 0; k < far.size(); ++k) {
    const auto [a, b] = robot->collision_pairs()[k];
    const std::string label = name + " " + robot->link(a).name + " / " + robot->link(b).name;
    if (far[k]) {
      ++proven;
      EXPECT_GE(minimum[k], settings.cutoff) << label << ": proven far but sampled at " << minimum[k];
    } else if (minimum[k] < settings.cutoff) {
      ++close;
    } else {
      ++unproven_far;
    }
    // The single-pair entry point gives the same answer.
    EXPECT_EQ(link_pair_never_within(*robot, a, b, settings), far[k]) << label;
  }
  std::printf("%s: %zu self pairs, %d proven never within %.3f m (%.1f ms), %d sampled within, %d neither\n",
              name.c_str(), far.size(), proven, settings.cutoff, 1e3 * proof_s, close, unproven_far);
  EXPECT_GT(proven, 0) << name << ": the proof is vacuous";
  EXPECT_GT(close, 0) << name << ": the oracle found no close pair";
}

TEST(SelfPairReach, ProvenPairsNeverComeCloseOnDenseSamplesOfTheHand) { check_robot("allegro_rh", 20000); }

TEST(SelfPairReach, ProvenPairsNeverComeCloseOnDenseSamplesOfTheArm) { check_robot("fr3_allegro_rh", 5000); }

// Two links a distance apart along a prismatic joint: exact answers either side of the gap.
TEST(SelfPairReach, DecidesASlidingPairAtItsTrueClosestApproach) {
  // "a": sphere 0.01 at the origin; "b": sphere 0.01 at x = 0.2 in its frame, sliding along x in
  // [−2, 2] and turning about z in [−3, 3]: it can reach "a", so nothing is proven.
  const RobotModelPtr reaching = test::two_link_robot(test::sphere_xml(0.01), test::sphere_xml(0.01, "0.2 0 0"));
  const int a = reaching->link_index("a"), b = reaching->link_index("b");
  EXPECT_FALSE(link_pair_never_within(*reaching, a, b, SelfPairReachSettings{}));
  // "b" 0.2 m up the turning axis: it stays 0.2 − 0.02 = 0.18 m from "a" whatever q.
  const RobotModelPtr above = test::two_link_robot(test::sphere_xml(0.01), test::sphere_xml(0.01, "0 0 0.2"));
  SelfPairReachSettings settings;
  settings.cutoff = 0.17;
  EXPECT_TRUE(link_pair_never_within(*above, a, b, settings));
  settings.cutoff = 0.19;
  EXPECT_FALSE(link_pair_never_within(*above, a, b, settings));
}

TEST(SelfPairReach, RefusesBadSettingsByName) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  SelfPairReachSettings settings;
  settings.cutoff = std::nan("");
  EXPECT_THROW(self_pairs_never_within(*robot, settings), InputError);
  settings.cutoff = -1.0;
  try {
    self_pairs_never_within(*robot, settings);
    ADD_FAILURE() << "negative cutoff accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("cutoff"), std::string::npos) << error.what();
  }
  settings = SelfPairReachSettings{};
  settings.max_boxes_per_pair = 0;
  EXPECT_THROW(self_pairs_never_within(*robot, settings), InputError);
  EXPECT_THROW(link_pair_never_within(*robot, 0, 0, SelfPairReachSettings{}), InputError);
}

// The scene marks exactly the proven pairs, evaluate() gives bit-identical rows and gradients
// with and without the pruning, and the pruned rows are the inactive constant.
TEST(SelfPairReach, SceneRowsAreUnchangedByThePruning) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  const auto object = load_builtin_object("analytic_box");
  CollisionSettings on, off;
  off.prune_far_self_pairs = false;
  auto pruned = std::make_shared<CollisionScene>(robot, object, Eigen::Isometry3d::Identity(), on);
  auto full = std::make_shared<CollisionScene>(robot, object, Eigen::Isometry3d::Identity(), off);
  ASSERT_EQ(pruned->num_constraints(), full->num_constraints());
  EXPECT_EQ(static_cast<int>(full->solver_pairs().size()), full->num_constraints());
  SelfPairReachSettings reach;
  reach.cutoff = on.activation_distance;
  const std::vector<bool> far = self_pairs_never_within(*robot, reach);
  int never = 0;
  for (int k = 0; k < pruned->num_constraints(); ++k) {
    const bool expected = k < static_cast<int>(far.size()) && far[static_cast<size_t>(k)];
    EXPECT_EQ(pruned->never_active(k), expected) << "pair " << k;
    never += expected ? 1 : 0;
  }
  EXPECT_GT(never, 0);
  EXPECT_EQ(static_cast<int>(pruned->solver_pairs().size()), pruned->num_constraints() - never);
  EXPECT_TRUE(std::is_sorted(pruned->solver_pairs().begin(), pruned->solver_pairs().end()));

  CollisionEvaluator with(pruned), without(full);
  KinematicsData kin(*robot);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd q = test::configuration_near_object(*robot, *object, kin, rng, trial % 4, 0.005 * (trial % 5));
    Eigen::MatrixXd dg_with, dg_without;
    const Eigen::VectorXd g_with = test::constraint_values(with, kin, q, &dg_with);
    const Eigen::VectorXd g_without = test::constraint_values(without, kin, q, &dg_without);
    ASSERT_EQ(g_with, g_without) << "trial " << trial;
    ASSERT_EQ(dg_with, dg_without) << "trial " << trial;
    for (int k = 0; k < pruned->num_constraints(); ++k) {
      if (!pruned->never_active(k)) continue;
      EXPECT_FALSE(with.witnesses()[static_cast<size_t>(k)].active);
      EXPECT_EQ(g_with[k], on.activation_distance - pruned->pairs()[static_cast<size_t>(k)].required_distance);
    }
  }
}

}  // namespace
}  // namespace frogger
