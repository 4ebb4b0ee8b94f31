#pragma once
// SimOptions: every parameter of the MuJoCo physics check of a grasp (the paper's "shaky
// pickup" and the BODex-style six-gravity test), with the defaults the README states. SI units:
// m, s, rad, kg, N m. validate_sim_options() is the API-boundary check.
//
// The defaults of the pickup are the paper's protocol as its authors ran it (their repository's
// core/pickup.py and core/robots/*.py, the code behind Table I; README "Physics check" lists
// each fact): the trajectory, the perturbation, the thresholds, the controller's gains and
// minimum normal force, the contact friction of their Drake scene. What stays ours: MuJoCo
// instead of Drake, a kinematic (mocap) hand base instead of their tracked arm, the closing
// ramp with gravity off before the protocol starts, the time step.

#include <array>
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
  /// Sliding μ of every geom in the simulator. Default: the paper's Drake scene, where the
  /// object's collision geometry has μ = 0.7 and the fingertips none (Drake's parser default,
  /// 1.0), combined by Drake as 2 μ_a μ_b / (μ_a + μ_b) = 0.8235. The controller's QP uses its
  /// own μ (controller_friction_coefficient), as theirs did.
  double friction_coefficient = 2.0 * 0.7 * 1.0 / (0.7 + 1.0);
  /// MuJoCo contact dimensionality: 3 = point contact with friction (the metric's model),
  /// 4 adds torsional friction (soft finger), 6 adds rolling friction.
  int contact_dimension = 3;
  double torsional_friction_m = 0.005;  ///< used when contact_dimension ≥ 4
  /// Elliptic friction cones with impedance ratio `impratio`: MuJoCo's advice for grasping
  /// (friction constraints as stiff as normal ones, so held objects do not creep).
  bool elliptic_cones = true;
  double impratio = 10.0;
  /// Contact stiffness: MuJoCo's solref time constant of every contact (critically damped).
  /// MuJoCo's default 0.02 s lets a 1 N fingertip sink ~5 mm into a 30 g object (its soft
  /// contacts scale with the object's mass); 2 time steps is MuJoCo's stiffest stable setting,
  /// nearer the paper's stiff Drake point contact (1e6 N/m) and BODex's < 1 mm.
  double contact_time_constant_s = 0.004;
  double object_density = 150.0;        ///< kg/m³ (the paper's)
  /// The table (SimSceneSpec::table) supports the object. The paper's scene filters the
  /// table–object collision out (the grasp alone holds the object from the start): false.
  bool object_table_contact = false;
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
  /// f* from the contact-force QP (grasp_force_qp.hpp) with μ = controller_friction_coefficient
  /// and |τ| ≤ joint_torque_limit. Defaults: the paper's controller (its authors' code).
  int controller_pyramid_edges = 4;  ///< ns of the QP's inner friction pyramid
  /// μ of the QP's pyramid: the μ the grasp was planned with (the paper's 0.5).
  double controller_friction_coefficient = 0.5;
  /// Minimum normal force per fingertip: `controller_min_normal_force_n`, or
  /// `controller_light_min_normal_force_n` for an object of at most
  /// `controller_light_object_mass_kg` (the paper's 1 N, 0.25 N at ≤ 10 g); at least
  /// `controller_min_normal_force_load_factor` · m g / (μ n_c) (0: off, the paper's rule).
  double controller_min_normal_force_n = 1.0;
  double controller_light_min_normal_force_n = 0.25;
  double controller_light_object_mass_kg = 0.01;
  double controller_min_normal_force_load_factor = 0.0;
  /// PD on the object's pose error (position of its centre of mass; log map on SO(3)) in w_des:
  /// the paper's gains, 50 N/m, 5 N s/m, 50 N m/rad, 5 N m s/rad, whatever the object.
  double controller_position_stiffness = 50.0;
  double controller_position_damping = 5.0;
  double controller_rotation_stiffness = 50.0;
  double controller_rotation_damping = 5.0;
  /// The PD damps the object's velocity relative to the palm (false, the error's rate), or its
  /// world velocity (true, as the paper's code: during the 0.1 m/s lift that asks for a 0.5 N
  /// push against the lift).
  bool controller_damp_world_velocity = false;
  /// Weight of torque residuals in the QP: ‖S (G f − w_des)‖², S = diag(1, 1, 1, 1/L, 1/L, 1/L)
  /// with L this length (m); 1: force and torque residuals in N and N m unweighted (the
  /// paper's); 0: L = the object's radius of gyration.
  double controller_torque_weight_length_m = 1.0;
  /// Feed-forward of the hand base's commanded acceleration: the fingers' inverse dynamics at
  /// rest relative to the palm on the hand joints, the object's share in w_des
  /// (grasp_controller.hpp); false: quasi-static (gravity compensation only, as the paper).
  bool controller_base_acceleration_feedforward = false;
  /// Null-space joint PD toward q* (N m/rad, N m s/rad), projected by N(J_c); the paper's 5, 0.
  double controller_null_stiffness = 5.0;
  double controller_null_damping = 0.0;
  /// Damping of the pseudo-inverse in N = I − J_c⁺ J_c (m): J_c⁺ = J_cᵀ (J_c J_cᵀ + λ² I)⁻¹.
  double controller_pinv_damping_m = 1e-3;
  double controller_regularization = 1e-6;  ///< ε of the QP (dimensionless, forces in N)
  double controller_torque_slack_penalty = 1e4;  ///< ρ: exact penalty on torques over the limit
  /// Gravity also acts on the hand links the fingers move (their weight, compensated by the
  /// controller); the base and an arm are held by the kinematic base target either way.
  bool controller_hand_gravity = true;
  /// The closing starts with each fingertip just touching: a fingertip whose geometry MuJoCo
  /// finds overlapping the object at q* (the planned d_pen and tolerances, the simulator's
  /// convex pieces) is first moved back along its contact normal by that overlap (hand joints,
  /// damped least squares, a few passes), so the ramped contact forces press it in instead of
  /// the stiff contact's reaction kicking a light object away. q* stays the null-space target.
  bool controller_retract_initial_overlap = false;

  // --- Squeeze (both tests start with it) ----------------------------------------------------
  /// Servo squeeze: fingertip targets pushed this far into the object along the inward contact
  /// normal, through the hand Jacobian (damped least squares).
  double squeeze_depth_m = 0.005;
  /// Servo squeeze: ramp of the joint targets q* → q_squeeze; grasp controller: ramp of the
  /// contact forces from 0. Gravity off.
  double squeeze_time_s = 0.3;
  double settle_time_s = 0.3;   ///< then hold, gravity still off

  // --- Shaky pickup (the paper's protocol) --------------------------------------------------
  double gravity = 9.81;            ///< m/s², along −z of the world
  /// Gravity rises smoothly from 0 (no impact), then the base rests: together the paper's 0.5 s
  /// of gravity before the lift.
  double gravity_ramp_s = 0.2;
  double rest_time_s = 0.3;
  double lift_height_m = 0.20;      ///< base moved up this far (smooth profile) ...
  double lift_time_s = 2.0;         ///< ... in this time (the paper's 0.2 m in 2 s)
  double hold_time_s = 1.0;         ///< then held (the paper's 1 s)
  /// Sinusoidal perturbation of the base, from `shake_start_s` after the lift begins for
  /// `shake_time_s` (the paper's: 0.25 s into the lift until its end), along x, y, z with the
  /// amplitude `shake_translation_m` and the frequencies `shake_frequencies_hz` (the paper's
  /// 3 mm at 5, 4, 3 rad/s), about x, y, z with `shake_rotation_rad` at the same frequencies
  /// (the paper's: none); phases drawn from `seed`; the amplitude fades in and out over
  /// `shake_fade_s`.
  double shake_translation_m = 0.003;
  double shake_rotation_rad = 0.0;
  std::array<double, 3> shake_frequencies_hz = {5.0 / (2.0 * 3.14159265358979323846),
                                                4.0 / (2.0 * 3.14159265358979323846),
                                                3.0 / (2.0 * 3.14159265358979323846)};
  double shake_start_s = 0.25;
  double shake_time_s = 1.75;
  double shake_fade_s = 0.1;

  // --- The paper's own pickup, item by item (off by default; README "Calibration against the
  // paper's grasps": what each does to the agreement with their Drake outcomes) --------------
  /// The shaky pickup starts as the paper's: no closing ramp or settle, the grasp controller at
  /// full force from t = 0 at q* (fingertips overlapping the object as planned) with full
  /// gravity (no ramp); the reference poses (the controller's desired pose and the failure
  /// thresholds') are those at q*; the still period before the lift is gravity_ramp_s +
  /// rest_time_s (the paper's 0.5 s). Grasp controller only; the six-gravity test keeps its
  /// closing.
  bool paper_start = false;
  /// The lift's height linear in time (the paper's constant 0.1 m/s) instead of a smooth step.
  bool linear_lift = false;
  /// The shake's phases as the paper's code has them instead of drawn from `seed`: x = A
  /// sin(ω_x t), y = A cos(ω_y t), z = A cos(ω_z t), t from the start of the still period
  /// before the lift (the paper's t = 0); the seed then changes nothing.
  bool shake_phases_from_time = false;
  /// 0: the base trajectory is evaluated every step. N ≥ 2: sampled at N knots from the start
  /// of the still period to the lift's end and interpolated by a cubic spline with zero end
  /// velocities (the paper's 101 knots, 25 ms apart; engine/sim/base_trajectory.hpp).
  int base_trajectory_knots = 0;
  /// > 0: the base follows its trajectory at most this fast along each axis (m/s; the paper's
  /// differential IK bounds the end effector's translational velocity to ±0.1 m/s). 0: off.
  double base_speed_limit_m_s = 0.0;
  /// > 0: the base follows its (speed-limited) command through a second-order lag of this
  /// natural frequency (Hz) and `base_tracking_damping_ratio` along each axis, standing in for
  /// the paper's barely damped arm tracking (joint PD 500 N m/rad with 0.01 or 0.001 N m s/rad;
  /// base_trajectory.hpp). 0: off (the command itself).
  double base_tracking_frequency_hz = 0.0;
  double base_tracking_damping_ratio = 0.05;
  /// Failure when, from the end of the settle phase on, the object moves relative to where the
  /// palm carries it by more than these: its centre of mass by `max_translation_m` (only
  /// vertically when `max_translation_vertical_only`, as the paper: 7.5 cm in z), its frame by
  /// `max_rotation_rad` (the paper's 30°).
  double max_translation_m = 0.075;
  bool max_translation_vertical_only = true;
  double max_rotation_rad = 3.14159265358979323846 / 6.0;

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
