// RefineOptions::torque_reference: ε and h_fc of a grasp taken about the object's centre of
// mass do not depend on where the mesh file put the object frame's origin; about the origin ε
// does (the paper's choice). The min-weight metric l* depends on neither: moving the reference
// point is an invertible linear map of wrench space, which leaves {w : W w = 0} unchanged. Checked by moving the same physical object's mesh in its
// file (O shifted by d) and the object pose back by d, so that the same q grasps the same
// solid at the same place: every contact moves by d in O, the centre of mass too.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/object_model.hpp"
#include "refine/grasp_validation.hpp"
#include "refine_test_support.hpp"

namespace frogger {
namespace {

using ::testing::HasSubstr;

struct Metrics {
  double l_norm, epsilon, h_fc;
};

Metrics metrics_at(const RefineScenePtr& scene, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref) {
  GraspValidator validator(scene);
  const GraspEvaluation e = validator.evaluate(q, R_ref);
  return {e.normalized_min_weight, e.epsilon, e.force_closure_residual};
}

TEST(TorqueReference, AboutTheCenterOfMassTheMetricsDoNotDependOnTheFileOrigin) {
  const auto cone = load_builtin_object("cone");
  const Eigen::Vector3d d(0.05, -0.08, 0.03);  // the file's origin moved by −d: every vertex at +d
  TriangleMesh moved = builtin_object_mesh("cone");
  for (Eigen::Vector3d& v : moved.vertices) v += d;
  const auto shifted = ObjectModel::from_mesh(moved, "shifted cone");
  ASSERT_LT((shifted->mass_properties().center_of_mass - cone->mass_properties().center_of_mass - d).norm(), 1e-9);
  Eigen::Isometry3d X_WO_shifted = Eigen::Isometry3d::Identity();
  X_WO_shifted.translation() = -d;  // the same solid at the same place in the world

  const RobotModelPtr robot = test::robot_named("allegro_rh");
  const RefineScenePtr base_scene = RefineScene::create(robot, cone, Eigen::Isometry3d::Identity(), {});
  const HeuristicSampler sampler = make_sampler(*base_scene, test::reproducible_sampler_options());
  SamplerWorkspace workspace(*robot);
  std::mt19937_64 rng(7);
  int compared = 0, origin_differs = 0;
  for (int k = 0; k < 6; ++k) {
    const InitialGuess guess = sampler.sample(rng, workspace);
    const Eigen::Matrix3d R_ref = guess.base.q_WB.toRotationMatrix();
    for (const TorqueReference reference : {TorqueReference::kCenterOfMass, TorqueReference::kObjectOrigin}) {
      RefineOptions options;
      options.torque_reference = reference;
      const Metrics a = metrics_at(RefineScene::create(robot, cone, Eigen::Isometry3d::Identity(), options),
                                   guess.q, R_ref);
      const Metrics b = metrics_at(RefineScene::create(robot, shifted, X_WO_shifted, options), guess.q, R_ref);
      if (reference == TorqueReference::kCenterOfMass) {
        EXPECT_NEAR(a.l_norm, b.l_norm, 1e-7) << "guess " << k;
        EXPECT_NEAR(a.epsilon, b.epsilon, 1e-7) << "guess " << k;
        EXPECT_NEAR(a.h_fc, b.h_fc, 1e-6 * std::max(1.0, std::abs(a.h_fc))) << "guess " << k;
        ++compared;
      } else {
        // l* is invariant under any invertible linear map T of wrench space ({w : T W w = 0} =
        // {w : W w = 0}), and moving the reference point is one: [f; τ − c × f]. ε is not.
        EXPECT_NEAR(a.l_norm, b.l_norm, 1e-7) << "guess " << k;
        origin_differs += std::abs(a.epsilon - b.epsilon) > 1e-6 ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(compared, 6);
  EXPECT_GT(origin_differs, 0) << "about the origin, moving O should change epsilon";
}

TEST(TorqueReference, SceneReferencePointFollowsTheOption) {
  const auto cone = load_builtin_object("cone");
  const RobotModelPtr robot = test::robot_named("allegro_rh");
  RefineOptions options;
  EXPECT_EQ(RefineScene::create(robot, cone, Eigen::Isometry3d::Identity(), options)->p_OR(),
            cone->mass_properties().center_of_mass);
  options.torque_reference = TorqueReference::kObjectOrigin;
  EXPECT_EQ(RefineScene::create(robot, cone, Eigen::Isometry3d::Identity(), options)->p_OR(), Eigen::Vector3d::Zero());
  EXPECT_EQ(parse_torque_reference("com", "--torque-reference"), TorqueReference::kCenterOfMass);
  EXPECT_EQ(parse_torque_reference("origin", "--torque-reference"), TorqueReference::kObjectOrigin);
  EXPECT_STREQ(to_string(TorqueReference::kCenterOfMass), "com");
  try {
    parse_torque_reference("centroid", "--torque-reference");
    ADD_FAILURE() << "accepted 'centroid'";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--torque-reference"));
    EXPECT_THAT(e.what(), HasSubstr("com, origin"));
  }
  RefineOptions bad;
  bad.torque_reference = static_cast<TorqueReference>(7);
  EXPECT_THROW(validate_refine_options(bad), InputError);
}

}  // namespace
}  // namespace frogger
