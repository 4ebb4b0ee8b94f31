#pragma once
// SimOptions: every parameter of the MuJoCo physics check of a grasp (the paper's "shaky
// pickup" and the BODex-style six-gravity test), with the defaults the README states. SI units:
// m, s, rad, kg, N m. validate_sim_options() is the API-boundary check.

#include <cstdint>

namespace frogger {

struct SimOptions {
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
  /// Position servos of the hand joints (Allegro-like: 0.7 N m is the URDF effort limit).
  double joint_stiffness = 3.0;     ///< kp (N m/rad or N/m)
  double joint_damping = 0.1;       ///< kd as joint damping (N m s/rad)
  double joint_armature = 0.001;    ///< reflected rotor inertia (kg m²)
  double joint_torque_limit = 0.7;  ///< |τ| ≤ this (N m or N)
  /// Weld of the hand base to its kinematic (mocap) target: MuJoCo solref time constant (s).
  double base_weld_time_constant_s = 0.01;

  // --- Squeeze (both tests start with it) ----------------------------------------------------
  /// Fingertip targets pushed this far into the object along the inward contact normal,
  /// through the hand Jacobian (damped least squares).
  double squeeze_depth_m = 0.005;
  double squeeze_time_s = 0.3;  ///< ramp of the joint targets q* → q_squeeze, gravity off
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
  /// palm by more than these.
  double max_translation_m = 0.02;
  double max_rotation_rad = 0.2618;  ///< 15°

  // --- Six-gravity test (BODex) --------------------------------------------------------------
  bool run_gravity_test = true;
  double gravity_test_time_s = 1.0;       ///< per direction ±x, ±y, ±z, base held still
  double gravity_test_max_drift_m = 0.02; ///< success when the object stays within this

  /// Seed of the perturbation phases; the same seed gives the same outcome.
  std::uint64_t seed = 0;
};

/// Throws InputError naming the field ("SimOptions.timestep_s", ...) unless every option is
/// finite and in range.
void validate_sim_options(const SimOptions& options);

}  // namespace frogger
