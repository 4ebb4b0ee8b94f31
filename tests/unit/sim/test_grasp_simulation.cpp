// The physics check on real grasps: a grasp the refiner found on a sphere (allegro_rh, four
// fingertips enveloping it) holds through the shaky pickup and the six-gravity test under the
// paper's grasp controller (the default) and under the servo squeeze, with sub-millimetre
// penetration under the controller; the same grasp with the hand pulled back 6 cm (fingers off
// the object) fails both under either controller; the outcome is deterministic for a seed.
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "object/object_model.hpp"
#include "refine/refine_scene.hpp"
#include "refine/refiner.hpp"
#include "refine/trial_loop.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"
#include "robot/kinematics_data.hpp"
#include "common/error.hpp"
#include "sim/grasp_controller.hpp"
#include "sim/grasp_simulation.hpp"
#include "sim/squeeze.hpp"

namespace frogger {
namespace {

struct SphereGrasp {
  RobotModelPtr robot;
  std::shared_ptr<const ObjectModel> object;
  RefineResult result;
};

// The first feasible trial from seed 0, reproducible (IK time cap off).
const SphereGrasp& sphere_grasp() {
  static const SphereGrasp grasp = [] {
    SphereGrasp g;
    g.robot = load_builtin_robot("allegro_rh");
    g.object = ObjectModel::from_primitive(Primitive::sphere(0.04));
    RefineOptions options;
    options.max_solves_per_trial = 20;
    const RefineScenePtr scene = RefineScene::create(g.robot, g.object, Eigen::Isometry3d::Identity(), options);
    SamplerOptions sampler_options;
    sampler_options.ik.time_limit_s = std::numeric_limits<double>::infinity();
    const HeuristicSampler sampler = make_sampler(*scene, sampler_options);
    RefineWorkspace workspace(scene);
    SamplerWorkspace sampler_workspace(*g.robot);
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      const TrialResult trial = run_trial(workspace, sampler, sampler_workspace, candidate_seed(0, seed));
      if (trial.feasible) {
        g.result = trial.result;
        break;
      }
    }
    return g;
  }();
  return grasp;
}

SimSceneSpec spec_for(const SphereGrasp& g, const Eigen::VectorXd& q) {
  SimSceneSpec spec;
  spec.robot = g.robot;
  spec.object = g.object;
  spec.object_geometry = object_collision_geometry(*g.object);
  spec.q = q;
  spec.R_ref = g.result.R_ref;
  return spec;
}

TEST(GraspSimulation, RefinedSphereGraspHolds) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible()) << "the refiner found no sphere grasp";
  const SimScene scene(spec_for(g, g.result.q));
  ASSERT_EQ(scene.spec().options.pickup_controller, PickupController::kGraspController);  // the default
  const GraspSimulationResult r = simulate_grasp(scene);
  EXPECT_EQ(r.fingertips_in_contact, 4);
  EXPECT_TRUE(r.shaky_pickup.success) << "failed in " << r.shaky_pickup.failed_phase << ", moved "
                                      << r.shaky_pickup.max_translation_m << " m, turned "
                                      << r.shaky_pickup.max_rotation_rad << " rad";
  EXPECT_LT(r.shaky_pickup.max_translation_m, scene.spec().options.max_translation_m);
  EXPECT_EQ(r.gravity_episodes.size(), 6u);
  EXPECT_TRUE(r.gravity_success) << r.gravity_successes << "/6 gravity directions held";
  EXPECT_TRUE(r.warnings.empty());
  // Pressed at f_min, not pushed in: BODex's bar is 1 mm.
  EXPECT_GT(r.penetration_m, 0.0);
  EXPECT_LT(r.penetration_m, 1e-3);
  // Diagnostics: at q* the tip spheres sink into the sphere by at most d_pen (the hand's own,
  // options leave it unset) + the check's
  // collision tolerance; no other link touches it; every fingertip stays on through the pickup
  // and the torque limits never bind for a 40 g ball.
  const RefineOptions refine_defaults;
  EXPECT_GT(r.initial_penetration_m, 0.0);
  EXPECT_LT(r.initial_penetration_m, g.robot->fingertip_penetration() + refine_defaults.tolerances.collision);
  EXPECT_EQ(r.other_links_in_contact, 0);
  EXPECT_EQ(r.shaky_pickup.min_fingertips_in_contact, 4);
  EXPECT_LT(r.shaky_pickup.max_torque_excess_n_m, 1e-9);
  EXPECT_GT(r.shaky_pickup.max_force_residual_n, 0.0);
  // Shaky pickup: close 0.3 + settle 0.3, then the paper's protocol: gravity 0.2 + rest 0.3,
  // lift 2.0 (shaken from 0.25 s to its end), hold 1.0; six gravity episodes of 1.6 s.
  EXPECT_NEAR(r.simulated_time_s, 4.1 + 6 * 1.6, 0.05);
}

TEST(GraspSimulation, ServoSqueezeHoldsTheSphereGrasp) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible());
  SimSceneSpec spec = spec_for(g, g.result.q);
  spec.options.pickup_controller = PickupController::kServoSqueeze;
  const SimScene scene(spec);
  const GraspSimulationResult r = simulate_grasp(scene);
  EXPECT_EQ(r.fingertips_in_contact, 4);
  EXPECT_TRUE(r.shaky_pickup.success) << "failed in " << r.shaky_pickup.failed_phase;
  EXPECT_TRUE(r.gravity_success) << r.gravity_successes << "/6 gravity directions held";
  EXPECT_GT(r.penetration_m, 0.0);  // the targets sit 5 mm inside: the servos press in
}

TEST(GraspSimulation, ControllerNeedsTorqueMotors) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible());
  SimSceneSpec spec = spec_for(g, g.result.q);
  spec.options.pickup_controller = PickupController::kServoSqueeze;
  const SimScene scene(spec);
  EXPECT_THROW(GraspController{scene}, InputError);
  spec.options.controller_friction_coefficient = 0.0;
  EXPECT_THROW(SimScene{spec}, InputError);
  EXPECT_THROW(parse_pickup_controller("pid", "--pickup-controller"), InputError);
  EXPECT_EQ(parse_pickup_controller("servo_squeeze", "x"), PickupController::kServoSqueeze);
  EXPECT_STREQ(to_string(PickupController::kGraspController), "grasp_controller");
}

TEST(GraspSimulation, FingersOffTheObjectFail) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible());
  // Pull the hand back along its palm normal: every fingertip leaves the sphere.
  KinematicsData kinematics(*g.robot);
  kinematics.R_ref = g.result.R_ref;
  forward_kinematics(*g.robot, kinematics, g.result.q);
  const Eigen::Vector3d normal_W = kinematics.R_WL[static_cast<size_t>(g.robot->palm().link)] * g.robot->palm().normal_L;
  Eigen::VectorXd q = g.result.q;
  for (int k = 0; k < 3; ++k) q[k] -= 0.06 * normal_W[k];
  for (PickupController controller : {PickupController::kGraspController, PickupController::kServoSqueeze}) {
    SCOPED_TRACE(to_string(controller));
    SimSceneSpec spec = spec_for(g, q);
    spec.options.pickup_controller = controller;
    const SimScene scene(spec);
    const GraspSimulationResult r = simulate_grasp(scene);
    EXPECT_EQ(r.fingertips_in_contact, 0);
    EXPECT_EQ(r.penetration_m, 0.0);
    EXPECT_EQ(r.initial_penetration_m, 0.0);
    EXPECT_EQ(r.other_links_in_contact, 0);
    EXPECT_EQ(r.shaky_pickup.min_fingertips_in_contact, 0);
    EXPECT_FALSE(r.shaky_pickup.success);
    // Falls as soon as gravity acts: past 7.5 cm before the lift begins.
    EXPECT_TRUE(r.shaky_pickup.failed_phase == "gravity" || r.shaky_pickup.failed_phase == "rest")
        << r.shaky_pickup.failed_phase;
    EXPECT_LT(r.shaky_pickup.failure_time_s, 0.6 + 0.5);
    EXPECT_FALSE(r.gravity_success);
    EXPECT_LE(r.gravity_successes, 1);  // at most the direction that pushes it into the palm
  }
}

TEST(GraspSimulation, MinimumNormalForceIsThePapersRule) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible());
  SimSceneSpec spec = spec_for(g, g.result.q);
  {
    const SimScene scene(spec);  // a 40 g sphere: 1 N per fingertip
    const GraspController controller(scene);
    EXPECT_GT(controller.object_mass(), 0.01);
    EXPECT_DOUBLE_EQ(controller.min_normal_force(), 1.0);
  }
  spec.options.controller_light_object_mass_kg = 1.0;  // now "very light": 0.25 N
  {
    const SimScene scene(spec);
    EXPECT_DOUBLE_EQ(GraspController(scene).min_normal_force(), 0.25);
  }
  spec.options.controller_light_object_mass_kg = 0.01;
  spec.options.controller_min_normal_force_load_factor = 100.0;  // the load bound wins
  {
    const SimScene scene(spec);
    const GraspController controller(scene);
    const double share = controller.object_mass() * spec.options.gravity /
                         (spec.options.controller_friction_coefficient * 4.0);
    EXPECT_NEAR(controller.min_normal_force(), 100.0 * share, 1e-12);
  }
}

TEST(GraspSimulation, FailurePhaseNamesTheShakeWhenItIsOn) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible());
  // Phases: close and settle 0.6 s, gravity 0.2, rest 0.3; the lift starts at 1.1 s and lasts
  // 2.0 s, the shake runs from 0.25 s into it to its end, the hold 1.0 s.
  for (double threshold : {1e-6, 2e-3, 4e-3, 8e-3}) {
    SCOPED_TRACE(threshold);
    SimSceneSpec spec = spec_for(g, g.result.q);
    spec.options.run_gravity_test = false;
    spec.options.max_translation_m = threshold;  // vertical deviation of the centre of mass
    spec.options.max_translation_vertical_only = true;
    const GraspSimulationResult r = simulate_grasp(SimScene(spec));
    const ShakyPickupResult& p = r.shaky_pickup;
    if (p.success) {
      EXPECT_LE(p.max_translation_m, threshold);
      continue;
    }
    EXPECT_GT(p.max_translation_m, threshold);
    const double t = p.failure_time_s;
    const char* expected = t <= 0.8 ? "gravity" : t <= 1.1 ? "rest" : t <= 1.35 ? "lift" : t <= 3.1 ? "lift+shake" : "hold";
    EXPECT_EQ(p.failed_phase, expected) << "at t = " << t;
  }
}

TEST(GraspSimulation, SameSeedSameOutcome) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible());
  SimSceneSpec spec = spec_for(g, g.result.q);
  spec.options.run_gravity_test = false;
  spec.options.seed = 3;
  const SimScene scene(spec);
  const GraspSimulationResult a = simulate_grasp(scene);
  const GraspSimulationResult b = simulate_grasp(SimScene(spec));
  EXPECT_EQ(a.shaky_pickup.success, b.shaky_pickup.success);
  EXPECT_EQ(a.shaky_pickup.max_translation_m, b.shaky_pickup.max_translation_m);  // bitwise
  EXPECT_EQ(a.shaky_pickup.max_rotation_rad, b.shaky_pickup.max_rotation_rad);
  EXPECT_EQ(a.penetration_m, b.penetration_m);
  EXPECT_EQ(a.squeeze_drift_m, b.squeeze_drift_m);
  spec.options.seed = 4;  // other shake phases: another trajectory
  const GraspSimulationResult c = simulate_grasp(SimScene(spec));
  EXPECT_NE(a.shaky_pickup.max_translation_m, c.shaky_pickup.max_translation_m);
}

TEST(GraspSimulation, PapersStartAndTrajectory) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible());
  // The paper's pickup item by item: no closing (full force and gravity from q*), its 101-knot
  // spline of a linear lift, its shake phases without a fade, the 0.1 m/s speed bound.
  SimSceneSpec spec = spec_for(g, g.result.q);
  spec.options.run_gravity_test = false;
  spec.options.paper_start = true;
  spec.options.base_trajectory_knots = 101;
  spec.options.linear_lift = true;
  spec.options.shake_phases_from_time = true;
  spec.options.shake_fade_s = 0.0;
  spec.options.base_speed_limit_m_s = 0.1;
  spec.options.seed = 3;
  // A short lift and hold (two pickups in a unit test that also runs under ASan).
  spec.options.lift_time_s = 0.6;
  spec.options.shake_time_s = 0.35;
  spec.options.hold_time_s = 0.2;
  const GraspSimulationResult a = simulate_grasp(SimScene(spec));
  // Nothing ran before the protocol: the "after closing" diagnostics are those at q*.
  EXPECT_EQ(a.squeeze_drift_m, 0.0);
  EXPECT_EQ(a.penetration_m, a.initial_penetration_m);
  EXPECT_EQ(a.fingertips_in_contact, 4);
  if (a.shaky_pickup.success) {
    EXPECT_NEAR(a.simulated_time_s, 0.5 + 0.6 + 0.2, 0.005);  // still, lift, hold: no closing
  } else {
    EXPECT_NE(a.shaky_pickup.failed_phase, "gravity");  // full gravity from the start: no ramp phase
    EXPECT_NE(a.shaky_pickup.failed_phase, "unstable");
  }
  // The phases come from the time, not the seed: another seed, the same run (bitwise).
  spec.options.seed = 4;
  const GraspSimulationResult b = simulate_grasp(SimScene(spec));
  EXPECT_EQ(a.shaky_pickup.success, b.shaky_pickup.success);
  EXPECT_EQ(a.shaky_pickup.max_translation_m, b.shaky_pickup.max_translation_m);
  EXPECT_EQ(a.shaky_pickup.max_rotation_rad, b.shaky_pickup.max_rotation_rad);
  EXPECT_EQ(a.simulated_time_s, b.simulated_time_s);
}

// SimOptions::controller_retract_initial_overlap: the sphere grasp with every fingertip pushed
// 3 mm into the ball starts, after the retraction, with no fingertip overlapping it (MuJoCo's
// own contact distances are the oracle) and each planned contact point just outside the
// surface (our SDF; within 2 mm, since c_i is not the tip sphere's deepest point); only hand
// joints moved. With the option on, the pushed-in grasp still holds.
TEST(GraspSimulation, RetractionStartsTheFingertipsTouching) {
  const SphereGrasp& g = sphere_grasp();
  ASSERT_TRUE(g.result.feasible());
  const Eigen::VectorXd q_in =
      squeeze_configuration(*g.robot, g.result.q, g.result.R_ref, *g.object, Eigen::Isometry3d::Identity(), 0.003);
  SimSceneSpec spec = spec_for(g, q_in);
  spec.options.run_gravity_test = false;
  const SimScene scene(spec);
  MjDataPtr data = scene.make_data();
  const Eigen::VectorXd before = fingertip_overlaps(scene, *data);
  ASSERT_EQ(before.size(), 4);
  EXPECT_GT(before.minCoeff(), 2e-3);  // every tip sunk about 3 mm
  const Eigen::VectorXd qpos_before = Eigen::Map<const Eigen::VectorXd>(data->qpos, scene.model().nq);
  retract_initial_overlap(scene, *data);
  EXPECT_LE(fingertip_overlaps(scene, *data).maxCoeff(), 0.0);
  SdfQueryOptions sdf_options;
  sdf_options.hessian = HessianMethod::kNone;
  SdfResult sdf;
  for (int i = 0; i < 4; ++i) {
    g.object->query(scene.fingertip_position(*data, i), sdf_options, sdf);
    EXPECT_GT(sdf.distance, -2e-4) << "fingertip " << i;
    EXPECT_LT(sdf.distance, 2e-3) << "fingertip " << i;  // c_i lies off the sphere's deepest point
  }
  // The base (the free root and its target) and the object did not move; hand joints did.
  const RobotModel& robot = *g.robot;
  double hand_motion = 0.0;
  for (int c = 0; c < robot.nq(); ++c) {
    const int adr = scene.coordinate_qpos(c);
    if (adr < 0) continue;
    if (scene.coordinate_actuator(c) >= 0) {
      hand_motion = std::max(hand_motion, std::abs(data->qpos[adr] - qpos_before[adr]));
    } else {
      EXPECT_EQ(data->qpos[adr], qpos_before[adr]) << "coordinate " << c;
    }
  }
  EXPECT_GT(hand_motion, 1e-3);
  const Eigen::Isometry3d X_WO = scene.object_pose(*data);
  EXPECT_LT((X_WO.translation() - spec.X_WO.translation()).norm(), 1e-12);

  spec.options.controller_retract_initial_overlap = true;
  const GraspSimulationResult r = simulate_grasp(SimScene(spec));
  EXPECT_EQ(r.fingertips_in_contact, 4);
  EXPECT_TRUE(r.shaky_pickup.success) << "failed in " << r.shaky_pickup.failed_phase;
}

}  // namespace
}  // namespace frogger
