// Bad options and bad initial guesses are rejected with an InputError naming the field.

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "refine/refiner.hpp"
#include "refine_test_support.hpp"

namespace frogger {
namespace {

using ::testing::HasSubstr;

std::string rejection(const RefineOptions& options) {
  try {
    validate_refine_options(options);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(RefineOptions, DefaultsAreValid) { EXPECT_NO_THROW(validate_refine_options(RefineOptions{})); }

TEST(RefineOptions, RejectsNonPositiveFriction) {
  for (double mu : {0.0, -0.5, std::numeric_limits<double>::quiet_NaN()}) {
    RefineOptions options;
    options.friction_coefficient = mu;
    EXPECT_THAT(rejection(options), HasSubstr("friction_coefficient")) << "mu = " << mu;
  }
}

TEST(RefineOptions, RejectsPyramidWithFewerThanThreeSides) {
  RefineOptions options;
  options.pyramid_sides = 2;
  EXPECT_THAT(rejection(options), HasSubstr("pyramid_sides"));
}

TEST(RefineOptions, RejectsOtherOutOfRangeFields) {
  RefineOptions options;
  options.min_normalized_min_weight = 1.5;
  EXPECT_THAT(rejection(options), HasSubstr("min_normalized_min_weight"));
  options = {};
  options.fingertip_penetration = -1e-3;
  EXPECT_THAT(rejection(options), HasSubstr("fingertip_penetration"));
  options = {};
  options.activation_distance = options.min_distance;
  EXPECT_THAT(rejection(options), HasSubstr("activation_distance"));
  options = {};
  options.max_evaluations = 0;
  EXPECT_THAT(rejection(options), HasSubstr("max_evaluations"));
  for (double f : {-1e-6, 2.0, std::numeric_limits<double>::quiet_NaN()}) {
    options = {};
    options.ftol_rel = f;
    EXPECT_THAT(rejection(options), HasSubstr("ftol_rel")) << "ftol_rel = " << f;
  }
  options = {};
  options.trial_time_limit_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(rejection(options), HasSubstr("trial_time_limit_s"));
  options = {};
  options.tolerances.surface = 0.0;
  EXPECT_THAT(rejection(options), HasSubstr("tolerances.surface"));
  for (double r : {-1e-3, 0.03, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    options = {};
    options.edge_margin = r;
    EXPECT_THAT(rejection(options), HasSubstr("edge_margin")) << "r = " << r;
  }
  options = {};
  options.edge_margin = 0.02;
  EXPECT_EQ(rejection(options), "");
  options.tolerances.edge_margin = 0.0;
  EXPECT_THAT(rejection(options), HasSubstr("tolerances.edge_margin"));
}

TEST(RefineOptions, SceneCreationValidatesOptions) {
  RefineOptions options;
  options.pyramid_sides = 1;
  try {
    test::make_scene("allegro_rh", "analytic_sphere", options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("pyramid_sides"));
  }
}

class RefineInputTest : public ::testing::Test {
 protected:
  RefineScenePtr scene_ = test::make_scene("allegro_rh", "analytic_sphere");
};

TEST_F(RefineInputTest, RejectsNanInInitialGuess) {
  RefineWorkspace workspace(scene_);
  Eigen::VectorXd q0 = scene_->robot().nominal_q();
  q0[7] = std::numeric_limits<double>::quiet_NaN();
  try {
    refine(workspace, q0);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("q0[7]"));
    EXPECT_THAT(error.what(), HasSubstr("not finite"));
  }
}

TEST_F(RefineInputTest, RejectsInitialGuessOfWrongLength) {
  RefineWorkspace workspace(scene_);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(scene_->nq() - 1);
  try {
    refine(workspace, q0);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("q0 has size 21"));
    EXPECT_THAT(error.what(), HasSubstr("nq = 22"));
  }
}

TEST_F(RefineInputTest, RejectsTableSceneWithObjectBelowTheTable) {
  RefineOptions options;
  options.table = true;
  const auto object = load_builtin_object("analytic_box");
  EXPECT_THROW(RefineScene::create(test::robot_named("fr3_allegro_rh"), object,
                                   Eigen::Isometry3d::Identity(), options),
               InputError);
  EXPECT_NO_THROW(RefineScene::create(test::robot_named("fr3_allegro_rh"), object,
                                      table_object_pose(*object), options));
}

TEST(CandidateSeed, DependsOnSeedAndIndex) {
  EXPECT_EQ(candidate_seed(7, 3), candidate_seed(7, 3));
  EXPECT_NE(candidate_seed(7, 3), candidate_seed(7, 4));
  EXPECT_NE(candidate_seed(7, 3), candidate_seed(8, 3));
  EXPECT_NE(candidate_seed(0, 1), candidate_seed(1, 0));
}

// The fingertip–object bound −d_pen of every fingertip link of `scene`'s collision scene.
std::vector<double> fingertip_bounds(const RefineScene& scene) {
  std::vector<double> bounds;
  for (const CollisionPair& pair : scene.collision_scene()->pairs()) {
    if (pair.kind != PairKind::kObject) continue;
    for (const Fingertip& tip : scene.robot().fingertips()) {
      if (tip.link == pair.link_a) bounds.push_back(pair.required_distance);
    }
  }
  return bounds;
}

TEST(RefineOptions, UnsetFingertipPenetrationIsTheRobots) {
  for (const auto& [robot, d_pen] : {std::pair{"allegro_rh", 1e-3}, std::pair{"barrett_bh280", 3e-3}}) {
    SCOPED_TRACE(robot);
    const RefineScenePtr scene = test::make_scene(robot, "analytic_sphere");
    ASSERT_TRUE(scene->options().fingertip_penetration.has_value());
    EXPECT_EQ(*scene->options().fingertip_penetration, d_pen);
    EXPECT_EQ(*scene->options().fingertip_penetration, scene->robot().fingertip_penetration());
    const std::vector<double> bounds = fingertip_bounds(*scene);
    EXPECT_EQ(bounds.size(), scene->robot().fingertips().size());
    for (double bound : bounds) EXPECT_EQ(bound, -d_pen);
  }
  // An explicit value wins over the robot's, also 0 and the paper's 3 mm on allegro_rh.
  for (double explicit_d_pen : {0.0, 2e-3, 3e-3}) {
    RefineOptions options;
    options.fingertip_penetration = explicit_d_pen;
    const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_sphere", options);
    EXPECT_EQ(*scene->options().fingertip_penetration, explicit_d_pen);
    for (double bound : fingertip_bounds(*scene)) EXPECT_EQ(bound, -explicit_d_pen);
  }
}

}  // namespace
}  // namespace frogger
