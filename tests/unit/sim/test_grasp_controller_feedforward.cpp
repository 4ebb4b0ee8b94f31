// The grasp controller's base-acceleration feed-forward (SimOptions::
// controller_base_acceleration_feedforward) is the hand's inverse dynamics with its joints at rest
// relative to the palm: with the contact forces ramped out (ramp 0: w_des = 0, f_min = 0), no
// null-space PD and no hand gravity, the hand torques must equal MuJoCo's own inverse dynamics
// (mj_inverse, recursive Newton–Euler with the accelerations: an independent path from the
// controller's mass matrix row times q̈ plus qfrc_bias) for the base's acceleration and a turning
// base; with the option off they are zero. The pose PD's damping: an object moving with the palm
// has no error rate (w_des = 0) unless the controller damps the world velocity, as the paper's
// code (SimOptions::controller_damp_world_velocity): then w_des = −K_d v, −D_R ω.

#include <gtest/gtest.h>

#include "object/object_model.hpp"
#include "robot/builtin_robots.hpp"
#include "sim/grasp_controller.hpp"
#include "sim/object_collision.hpp"
#include "sim/sim_scene.hpp"
#include "sphere_off_hand_spec.hpp"

namespace frogger {
namespace {

SimSceneSpec free_hand_spec(bool feedforward) {
  SimSceneSpec spec = test::sphere_off_hand_spec();  // no contact
  spec.options.controller_null_stiffness = 0.0;
  spec.options.controller_null_damping = 0.0;
  spec.options.controller_hand_gravity = false;
  spec.options.controller_base_acceleration_feedforward = feedforward;
  return spec;
}

TEST(GraspControllerFeedforward, HandTorquesAreTheInverseDynamicsOfTheHandMovingWithThePalm) {
  const SimScene scene(free_hand_spec(true));
  const mjModel& model = scene.model();
  MjDataPtr data = scene.make_data();
  const int bdof = model.body_dofadr[scene.base_body()];
  // The base turning (angular velocity in its frame, as MuJoCo's free joint) and moving.
  const double base_velocity[6] = {0.1, -0.2, 0.05, 1.5, -0.7, 2.0};
  for (int j = 0; j < 6; ++j) data->qvel[bdof + j] = base_velocity[j];
  mj_step1(&model, data.get());
  ASSERT_EQ(data->ncon, 0);

  const Eigen::Vector3d a_WB(1.2, -0.8, 2.5), alpha_W(6.0, -9.0, 4.0);
  GraspController controller(scene);
  controller.hold_current_pose(*data);
  controller.set_base_acceleration(a_WB, alpha_W);
  controller.control(*data, Eigen::Vector3d::Zero(), false, 0.0);

  MjDataPtr oracle = scene.make_data();
  mj_copyData(oracle.get(), &model, data.get());
  for (int i = 0; i < model.nv; ++i) oracle->qacc[i] = 0.0;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WB(data->xmat + 9 * scene.base_body());
  const Eigen::Vector3d alpha_B = R_WB.transpose() * alpha_W;
  for (int j = 0; j < 3; ++j) {
    oracle->qacc[bdof + j] = a_WB[j];
    oracle->qacc[bdof + 3 + j] = alpha_B[j];
  }
  mj_inverse(&model, oracle.get());

  const RobotModel& robot = *scene.spec().robot;
  double largest = 0.0;
  int actuated = 0;
  for (int c = 0; c < robot.nq(); ++c) {
    const int a = scene.coordinate_actuator(c);
    if (a < 0) continue;
    ++actuated;
    const int dof = scene.coordinate_dof(c);
    // Hand joints at rest: no passive damping force, so qfrc_inverse is M q̈ + c on them.
    ASSERT_EQ(data->qvel[dof], 0.0);
    const double expected = oracle->qfrc_inverse[dof];
    ASSERT_LT(std::abs(expected), scene.spec().options.joint_torque_limit);  // not clamped
    EXPECT_NEAR(data->ctrl[a], expected, 1e-9 + 1e-7 * std::abs(expected)) << "coordinate " << c;
    largest = std::max(largest, std::abs(expected));
  }
  EXPECT_EQ(actuated, 16);
  EXPECT_GT(largest, 1e-4);  // the check compares torques that matter (N m)
}

TEST(GraspControllerFeedforward, OffMeansQuasiStatic) {
  const SimScene scene(free_hand_spec(false));
  MjDataPtr data = scene.make_data();
  mj_step1(&scene.model(), data.get());
  GraspController controller(scene);
  controller.hold_current_pose(*data);
  controller.set_base_acceleration(Eigen::Vector3d(1.2, -0.8, 2.5), Eigen::Vector3d(6.0, -9.0, 4.0));
  controller.control(*data, Eigen::Vector3d::Zero(), false, 0.0);
  for (int a = 0; a < scene.model().nu; ++a) EXPECT_NEAR(data->ctrl[a], 0.0, 1e-12) << "actuator " << a;
}

TEST(GraspControllerDamping, RelativeToThePalmOrTheWorld) {
  for (bool world : {false, true}) {
    SCOPED_TRACE(world);
    SimSceneSpec spec = free_hand_spec(false);
    spec.options.controller_damp_world_velocity = world;
    const SimScene scene(spec);
    const mjModel& model = scene.model();
    MjDataPtr data = scene.make_data();
    // Base and object translate together (free joints: linear velocity first, world frame).
    const Eigen::Vector3d v(0.03, -0.1, 0.2);
    for (int body : {scene.base_body(), scene.object_body()}) {
      for (int j = 0; j < 3; ++j) data->qvel[model.body_dofadr[body] + j] = v[j];
    }
    mj_step1(&model, data.get());
    GraspController controller(scene);
    controller.hold_current_pose(*data);
    controller.control(*data, Eigen::Vector3d::Zero(), false, 1.0);
    const Eigen::VectorXd& w = controller.desired_wrench();
    const Eigen::Vector3d expected_force = world ? Eigen::Vector3d(-spec.options.controller_position_damping * v)
                                                 : Eigen::Vector3d::Zero();
    EXPECT_LT((w.head<3>() - expected_force).norm(), 1e-9) << w.transpose();
    EXPECT_LT(w.tail<3>().norm(), 1e-9) << w.transpose();
  }
}

}  // namespace
}  // namespace frogger
