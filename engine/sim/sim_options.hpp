#pragma once
// SimOptions: every parameter of the MuJoCo physics check of a grasp (the paper's "shaky
// pickup" and the BODex-style six-gravity test), with the defaults the README states. SI units:
// m, s, rad, kg, N m. validate_sim_options() is the API-boundary check.

#include <cstdint>
#include <string>

namespace frogger {

/// How the hand holds the object in both tests.
enum class PickupController {
  /// The paper's grasp controller (method.md §10, engine/sim/grasp_controller.hpp): hand joints
  /// torque-controlled, contact forces from a QP every step, a PD on the object's pose.
  kGraspController,
  /// Position servos on the hand joints, targets squeezed `squeeze_depth_m` into the object.
  kServoSqueeze,
};

/// "grasp_controller" / "servo_squeeze".
const char* to_string(PickupController controller);
/// The inverse of to_string; InputError naming `field` for another name.
PickupController parse_pickup_controller(const std::string& name, const std::string& field);

struct SimOptions {
  PickupController pickup_controller = PickupController::kGraspController;

  // --- Scene ---------------------------------------------------------------------------------
  double timestep_s = 0.002;         ///< MuJoCo step (Euler; joint damping is implicit in it)
  double friction_coefficient = 0.7; ///< sliding μ of every geom (the refiner's default μ)
  /// MuJoCo contact dimensionality: 3 = point contact with friction (the metric's model),
  /// 4 adds torsional friction (soft finger), 6 adds rolling friction.
  int contact_dimension = 3;
  double torsional_friction_m = 0.005;  ///< used when contact_dimension ≥ 4
  /// Elliptic friction cones with impedance ratio `impratio`: MuJoCo's advice for grasping
  /// (friction constraints as stiff as normal ones, so held objects do not creep).
  bool elliptic_cones = true;
  double impratio = 10.0;
  double object_density = 150.0;        ///< kg/m³ (the paper's)
  /// Hand links have only collision primitives, no inertials: their mass comes from the geoms
  /// at this density (a bulk of aluminium and plastic; the Allegro hand weighs about 1 kg).
  double link_density = 1000.0;
  /// Position servos of the hand joints (servo squeeze; Allegro-like: 0.7 N m is the URDF
  /// effort limit). joint_damping, joint_armature and joint_torque_limit hold for both
  /// controllers (passive joint damping, rotor inertia, actuator saturation).
  double joint_stiffness = 3.0;     ///< kp (N m/rad or N/m)
  double joint_damping = 0.1;       ///< kd as joint damping (N m s/rad)
  double joint_armature = 0.001;    ///< reflected rotor inertia (kg m²)
  double joint_torque_limit = 0.7;  ///< |τ| ≤ this (N m or N)
  /// Weld of the hand base to its kinematic (mocap) target: MuJoCo solref time constant (s).
  double base_weld_time_constant_s = 0.01;

  // --- Grasp controller (pickup_controller = kGraspController; README "Physics check") ----
  /// τ = J_cᵀ f* + N(J_c)ᵀ [K_p (q* − q) − K_d q̇] + gravity compensation on the hand joints;
  /// f* from the contact-force QP (grasp_force_qp.hpp) with μ = friction_coefficient and
  /// |τ| ≤ joint_torque_limit.
  int controller_pyramid_edges = 4;  ///< ns of the QP's inner friction pyramid
  /// Minimum normal force per fingertip: f_min = max(floor, factor · m g / (μ n_c)), i.e. each
  /// fingertip alone carries `factor` times its share of the object's weight by friction (1.5:
  /// the weight plus about the shake's peak acceleration with the default shake, ≈ 0.3 g).
  double controller_min_normal_force_load_factor = 1.5;
  double controller_min_normal_force_floor_n = 0.05;  ///< N, for very light objects
  /// PD on the object's pose error (log map on SO(3)): a desired acceleration of a critically
  /// damped second-order system at this natural frequency, times the object's mass / inertia.
  double controller_pose_frequency_hz = 5.0;
  double controller_pose_damping_ratio = 1.0;
  /// Feed-forward of the hand base's commanded acceleration: the fingers' inverse dynamics at
  /// rest relative to the palm on the hand joints, the object's share in w_des
  /// (grasp_controller.hpp); false: quasi-static (gravity compensation only, as the paper).
  bool controller_base_acceleration_feedforward = true;
  /// Null-space joint PD toward q* (N m/rad, N m s/rad), projected by N(J_c).
  double controller_null_stiffness = 3.0;
  double controller_null_damping = 0.05;
  /// Damping of the pseudo-inverse in N = I − J_c⁺ J_c (m): J_c⁺ = J_cᵀ (J_c J_cᵀ + λ² I)⁻¹.
  double controller_pinv_damping_m = 1e-3;
  double controller_regularization = 1e-6;  ///< ε of the QP (dimensionless, forces in N)
  double controller_torque_slack_penalty = 1e4;  ///< ρ: exact penalty on torques over the limit
  /// Gravity also acts on the hand links the fingers move (their weight, compensated by the
  /// controller); the base and an arm are held by the kinematic base target either way.
  bool controller_hand_gravity = true;

  // --- Squeeze (both tests start with it) ----------------------------------------------------
  /// Servo squeeze: fingertip targets pushed this far into the object along the inward contact
  /// normal, through the hand Jacobian (damped least squares).
  double squeeze_depth_m = 0.005;
  /// Servo squeeze: ramp of the joint targets q* → q_squeeze; grasp controller: ramp of the
  /// contact forces from 0. Gravity off.
  double squeeze_time_s = 0.3;
  double settle_time_s = 0.3;   ///< then hold, gravity still off

  // --- Shaky pickup (the paper) -------------------------------------------------------------
  double gravity = 9.81;            ///< m/s², along −z of the world
  double gravity_ramp_s = 0.2;      ///< gravity rises smoothly from 0 (no impact)
  double lift_height_m = 0.10;      ///< base moved up this far (smooth profile) ...
  double lift_time_s = 1.0;         ///< ... in this time
  double hold_time_s = 0.5;         ///< then held still
  /// Then sinusoidal perturbations of the base along x, y, z and about x, y, z at once, each
  /// axis with a phase drawn from `seed`; the amplitude fades in over one period.
  double shake_translation_m = 0.01;
  double shake_rotation_rad = 0.1;
  double shake_frequency_hz = 2.0;
  double shake_time_s = 2.0;
  /// Success when, from the end of the settle phase on, the object never moves relative to the
  /// palm by more than these (translation of its centre of mass, rotation of its frame).
  double max_translation_m = 0.02;
  double max_rotation_rad = 0.2618;  ///< 15°

  // --- Six-gravity test (BODex) --------------------------------------------------------------
  bool run_gravity_test = true;
  double gravity_test_time_s = 1.0;       ///< per direction ±x, ±y, ±z, base held still
  double gravity_test_max_drift_m = 0.02; ///< success when the object's COM stays within this

  /// Seed of the perturbation phases; the same seed gives the same outcome.
  std::uint64_t seed = 0;
};

/// Throws InputError naming the field ("SimOptions.timestep_s", ...) unless every option is
/// finite and in range.
void validate_sim_options(const SimOptions& options);

}  // namespace frogger
