// The heuristic initial-guess sampler: palm placement, table rules, fingertip targets, base
// pose consistency, determinism and input errors. (The time per sample is a benchmark:
// tests/bench/sampler/bench_sampler.)
#include "sampler/heuristic_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "robot/kinematics.hpp"
#include "sampler/palm_frame.hpp"
#include "sampler_test_robots.hpp"

namespace frogger {
namespace {

using ObjectPtr = std::shared_ptr<const ObjectModel>;

ObjectPtr box_object(const Eigen::Vector3d& size) {
  return ObjectModel::from_primitive(Primitive::box(size));
}

// The arm setting: object resting on z = 0, 0.7 m in front of the arm base.
Eigen::Isometry3d on_table(const ObjectModel& object) {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.7, 0.0, -object.bounding_box().lower.z());
  return X_WO;
}

SamplerOptions table_options() {
  SamplerOptions options;
  options.table_height = 0.0;
  return options;
}

// Distance from the palm origin to the object's oriented box surface along the palm normal.
double palm_to_box_surface(const ObjectModel& object, const Eigen::Isometry3d& X_WO,
                           const Eigen::Isometry3d& X_WP) {
  const OrientedBox& box = object.oriented_box();
  const Eigen::Vector3d n = X_WP.linear().col(0);
  const Eigen::Vector3d centre = X_WO * box.center;
  const double support =
      ((X_WO.linear() * box.axes).transpose() * n).cwiseAbs().dot(box.half_extents);
  return n.dot(centre - X_WP.translation()) - support;
}

TEST(HeuristicSampler, FloatingPalmsFaceTheObjectAtTheRightDistance) {
  FROGGER_LOAD_ROBOT(robot, "allegro_rh");
  const ObjectPtr object = box_object(Eigen::Vector3d(0.06, 0.05, 0.09));
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  const HeuristicSampler sampler(robot, object, X_WO);
  EXPECT_DOUBLE_EQ(sampler.palm_distance(), 0.05);
  SamplerWorkspace ws(*robot);
  std::mt19937_64 rng(17);
  int approach_from_positive_z = 0;
  for (int i = 0; i < 100; ++i) {
    const InitialGuess guess = sampler.sample(rng, ws);
    const Eigen::Isometry3d& X_WP = guess.X_WP_target;
    const Eigen::Vector3d n = X_WP.linear().col(0);
    EXPECT_GT(n.dot(X_WO.translation() - X_WP.translation()), 0.0);
    EXPECT_NEAR(palm_to_box_surface(*object, X_WO, X_WP), 0.05, 1e-9);
    approach_from_positive_z += n.z() < 0.0 ? 1 : 0;

    // q and its base pose agree: FK with R_ref = R(base) puts the palm exactly on its target.
    KinematicsData data(*robot);
    Eigen::VectorXd q = guess.q;
    set_base_pose(*robot, data, guess.base, q);
    EXPECT_EQ(q, guess.q);
    EXPECT_EQ(guess.q.segment<3>(3), Eigen::Vector3d::Zero());
    forward_kinematics(*robot, data, guess.q);
    const Eigen::Isometry3d X_WP_reached = palm_pose_in_world(*robot, data);
    EXPECT_LT((X_WP_reached.matrix() - X_WP.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(guess.ik.palm_position_error, 1e-9);
    EXPECT_TRUE((guess.q.array() >= robot->q_lower().array()).all());
    EXPECT_TRUE((guess.q.array() <= robot->q_upper().array()).all());
    // The IK pulls the fingertips toward their targets (8 cm out, around the box).
    EXPECT_LT(guess.ik.max_fingertip_error, 0.06);
  }
  // Approach directions are spread over both signs of each axis.
  EXPECT_GT(approach_from_positive_z, 20);
  EXPECT_LT(approach_from_positive_z, 80);
}

TEST(HeuristicSampler, FingertipTargetsFollowTheHandLayout) {
  FROGGER_LOAD_ROBOT(robot, "allegro_rh");
  const ObjectPtr object = box_object(Eigen::Vector3d(0.08, 0.05, 0.03));
  const HeuristicSampler sampler(robot, object, Eigen::Isometry3d::Identity());
  const HandLayout& layout = sampler.hand_layout();
  ASSERT_GE(layout.thumb, 0);
  EXPECT_EQ(robot->fingertips()[static_cast<size_t>(layout.thumb)].name, "thumb");
  ASSERT_EQ(layout.fingers_by_spread.size(), 3u);
  SamplerWorkspace ws(*robot);
  std::mt19937_64 rng(3);
  const InitialGuess guess = sampler.sample(rng, ws);
  const Eigen::Isometry3d X_PW = guess.X_WP_target.inverse();
  const Eigen::Vector3d thumb_P =
      X_PW * guess.p_W_fingertip_targets[static_cast<size_t>(layout.thumb)];
  EXPECT_NEAR(thumb_P.x(), 0.08, 1e-12);
  // Fingers: same depth, opposite the thumb along d, evenly over ±4 cm along s.
  for (size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d p_P =
        X_PW * guess.p_W_fingertip_targets[static_cast<size_t>(layout.fingers_by_spread[k])];
    EXPECT_NEAR(p_P.x(), 0.08, 1e-12);
    EXPECT_NEAR(p_P.y(), -thumb_P.y(), 1e-12);
    EXPECT_NEAR(p_P.z(), -0.04 + 0.04 * static_cast<double>(k), 1e-12);
  }
  // Thumb and fingers are separated by the box width along the finger direction.
  const Eigen::Vector3d d = guess.X_WP_target.linear().col(1);
  const OrientedBox& box = object->oriented_box();
  EXPECT_NEAR(2.0 * std::abs(thumb_P.y()), 2.0 * (box.axes.transpose() * d).cwiseAbs().dot(box.half_extents),
              1e-12);
}

TEST(HeuristicSampler, HandLayoutOfEveryBuiltinHand) {
  for (const char* name : {"allegro_rh", "fr3_allegro_rh", "barrett_bh280"}) {
    const RobotModelPtr robot = load_builtin_robot(name);
    const HandLayout layout = compute_hand_layout(*robot);
    EXPECT_GE(layout.thumb, 0) << name;
    EXPECT_EQ(layout.fingers_by_spread.size() + 1, robot->fingertips().size()) << name;
    // The opposing digit: the Allegro thumb, the Barrett finger 3.
    const std::string thumb = robot->fingertips()[static_cast<size_t>(layout.thumb)].name;
    EXPECT_TRUE(thumb == "thumb" || thumb == "finger3") << name << ": " << thumb;
  }
}

TEST(HeuristicSampler, ShortObjectsOnATableAreApproachedFromAbove) {
  FROGGER_LOAD_ROBOT(robot, "fr3_allegro_rh");
  const ObjectPtr slab = box_object(Eigen::Vector3d(0.12, 0.09, 0.012));  // 1.2 cm high
  const Eigen::Isometry3d X_WO = on_table(*slab);
  const HeuristicSampler sampler(robot, slab, X_WO, table_options());
  EXPECT_NEAR(sampler.object_height(), 0.012, 1e-9);
  EXPECT_TRUE(sampler.requires_top_approach());
  EXPECT_DOUBLE_EQ(sampler.palm_distance(), 0.07);
  SamplerWorkspace ws(*robot);
  std::mt19937_64 rng(99);
  for (int i = 0; i < 30; ++i) {
    const InitialGuess guess = sampler.sample(rng, ws);
    const Eigen::Isometry3d& X_WP = guess.X_WP_target;
    EXPECT_LE(X_WP.linear()(2, 0), -0.7);  // palm normal points down
    EXPECT_GT(X_WP.translation().z(), 0.012);
    EXPECT_NEAR(palm_to_box_surface(*slab, X_WO, X_WP), 0.07, 1e-9);
    for (const Eigen::Vector3d& p : guess.p_W_fingertip_targets) EXPECT_GT(p.z(), 0.0);
    EXPECT_TRUE((guess.q.array() >= robot->q_lower().array()).all());
    EXPECT_TRUE((guess.q.array() <= robot->q_upper().array()).all());
  }
}

TEST(HeuristicSampler, TablePalmDistanceGrowsForLowObjects) {
  FROGGER_LOAD_ROBOT(robot, "fr3_allegro_rh");
  const auto distance_for_height = [&](double height) {
    const ObjectPtr object = box_object(Eigen::Vector3d(0.08, 0.07, height));
    return HeuristicSampler(robot, object, on_table(*object), table_options()).palm_distance();
  };
  EXPECT_NEAR(distance_for_height(0.09), 0.04, 1e-9);
  EXPECT_NEAR(distance_for_height(0.045), 0.04 + 0.015, 1e-9);  // 4 cm + (6 cm − H)
  EXPECT_NEAR(distance_for_height(0.02), 0.07, 1e-9);
}

TEST(HeuristicSampler, NoPalmBelowTheTableForTallObjects) {
  FROGGER_LOAD_ROBOT(robot, "fr3_allegro_rh");
  const ObjectPtr object = box_object(Eigen::Vector3d(0.06, 0.05, 0.12));
  const Eigen::Isometry3d X_WO = on_table(*object);
  SamplerOptions options = table_options();
  const HeuristicSampler sampler(robot, object, X_WO, options);
  EXPECT_FALSE(sampler.requires_top_approach());
  SamplerWorkspace ws(*robot);
  std::mt19937_64 rng(4);
  int side_approaches = 0;
  std::vector<double> palm_errors;
  for (int i = 0; i < 30; ++i) {
    const InitialGuess guess = sampler.sample(rng, ws);
    const Eigen::Isometry3d& X_WP = guess.X_WP_target;
    EXPECT_GE(X_WP.translation().z(), options.palm_table_clearance);
    EXPECT_NEAR(palm_to_box_surface(*object, X_WO, X_WP), 0.04, 1e-9);
    side_approaches += std::abs(X_WP.linear()(2, 0)) < 0.5 ? 1 : 0;
    palm_errors.push_back(guess.ik.palm_position_error);
  }
  EXPECT_GT(side_approaches, 0);
  // Many palm targets on the far side or low down are out of the arm's reach (candidates are
  // infeasible on purpose); the IK still brings the typical palm near its target.
  std::nth_element(palm_errors.begin(), palm_errors.begin() + 15, palm_errors.end());
  EXPECT_LT(palm_errors[15], 0.1);
}

TEST(HeuristicSampler, BarrettHandSamplesSatisfyCouplings) {
  FROGGER_LOAD_ROBOT(robot, "barrett_bh280");
  const HeuristicSampler sampler(robot, load_builtin_object("analytic_cylinder"),
                                 Eigen::Isometry3d::Identity());
  SamplerWorkspace ws(*robot);
  std::mt19937_64 rng(8);
  for (int i = 0; i < 20; ++i) {
    const InitialGuess guess = sampler.sample(rng, ws);
    EXPECT_LT((robot->coupling_A() * guess.q + robot->coupling_b()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(guess.ik.palm_position_error, 1e-9);
  }
}

TEST(HeuristicSampler, SameSeedGivesIdenticalGuesses) {
  for (const char* name : {"allegro_rh", "fr3_allegro_rh"}) {
    const RobotModelPtr robot = load_builtin_robot(name);
    const ObjectPtr object = box_object(Eigen::Vector3d(0.06, 0.05, 0.04));
    SamplerOptions options;
    options.ik.time_limit_s = std::numeric_limits<double>::infinity();  // only iteration caps
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    if (!robot->has_floating_base()) {
      options.table_height = 0.0;
      X_WO = on_table(*object);
    }
    const HeuristicSampler sampler(robot, object, X_WO, options);
    SamplerWorkspace ws_a(*robot), ws_b(*robot);
    std::mt19937_64 rng_a(123), rng_b(123), rng_c(124);
    for (int i = 0; i < 5; ++i) {
      const InitialGuess a = sampler.sample(rng_a, ws_a);
      const InitialGuess b = sampler.sample(rng_b, ws_b);
      EXPECT_EQ(a.q, b.q) << name;
      EXPECT_EQ(a.base.p_WB, b.base.p_WB) << name;
      EXPECT_EQ(a.base.q_WB.coeffs(), b.base.q_WB.coeffs()) << name;
    }
    EXPECT_NE(sampler.sample(rng_a, ws_a).q, sampler.sample(rng_c, ws_b).q) << name;
  }
}

TEST(HeuristicSampler, RejectsBadInputs) {
  FROGGER_LOAD_ROBOT(robot, "allegro_rh");
  const ObjectPtr object = box_object(Eigen::Vector3d(0.06, 0.05, 0.04));
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_THROW(HeuristicSampler(nullptr, object, I), InputError);
  EXPECT_THROW(HeuristicSampler(robot, nullptr, I), InputError);
  Eigen::Isometry3d scaled = I;
  scaled.linear() *= 2.0;
  EXPECT_THROW(HeuristicSampler(robot, object, scaled), InputError);
  Eigen::Isometry3d not_finite = I;
  not_finite.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(HeuristicSampler(robot, object, not_finite), InputError);

  const auto throws_with = [&](auto mutate) {
    SamplerOptions options;
    mutate(options);
    EXPECT_THROW(HeuristicSampler(robot, object, I, options), InputError);
  };
  throws_with([](SamplerOptions& o) { o.kappa = -1.0; });
  throws_with([](SamplerOptions& o) { o.palm_distance = std::numeric_limits<double>::quiet_NaN(); });
  throws_with([](SamplerOptions& o) { o.max_axis_attempts = 0; });
  throws_with([](SamplerOptions& o) { o.very_short_object_height = 0.1; });  // above "short"
  throws_with([](SamplerOptions& o) { o.top_approach_min_cos = 1.5; });
  throws_with([](SamplerOptions& o) { o.ik.max_iterations = 0; });
  throws_with([](SamplerOptions& o) { o.table_height = std::numeric_limits<double>::infinity(); });
  // An object sunk 2 cm into the table.
  throws_with([](SamplerOptions& o) { o.table_height = 0.0; });

  // A workspace built for another robot.
  const RobotModelPtr other = load_builtin_robot("barrett_bh280");
  const HeuristicSampler sampler(robot, object, I);
  SamplerWorkspace wrong(*other);
  std::mt19937_64 rng(1);
  EXPECT_THROW(sampler.sample(rng, wrong), InputError);
}

}  // namespace
}  // namespace frogger
