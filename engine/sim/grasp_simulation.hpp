#pragma once
// The physics check of one grasp (method.md §9, "pick success"), with the hand held by the
// controller SimOptions::pickup_controller selects (the paper's grasp controller by default,
// or the servo squeeze) in both tests:
//   shaky pickup (the paper's protocol): squeeze (servo) or force ramp (grasp controller) and
//     settle with gravity off, then gravity on, rest, lift and hold the hand base, shaken
//     (sinusoids along x, y, z, optionally about them) from SimOptions::shake_start_s into the
//     lift for shake_time_s; success when the object never moves relative to where the palm
//     carries it beyond SimOptions::max_translation_m (vertically, by default) /
//     max_rotation_rad;
//   six-gravity test (BODex): six episodes, each squeeze and settle, then gravity along ±x, ±y,
//     ±z with the base held still; an episode succeeds when the object stays within
//     SimOptions::gravity_test_max_drift_m; the test succeeds when all six do.
// Deterministic: the same scene and options (seed included) give the same result.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/sim_scene.hpp"

namespace frogger {

struct ShakyPickupResult {
  bool success = false;
  double max_translation_m = 0.0;  ///< largest deviation measured as the threshold is (m)
  double max_rotation_rad = 0.0;
  /// "" on success, else the phase in which a threshold was crossed ("gravity", "rest",
  /// "lift", "hold", with "+shake" while the shake is on: "lift+shake") or "unstable" when
  /// MuJoCo diverged.
  std::string failed_phase;
  double failure_time_s = 0.0;  ///< simulated time of the failure (s)
  // Diagnostics from the gravity ramp to the end (or the failure); they change nothing.
  /// Fewest fingertips touching the object at any step (MuJoCo contacts).
  int min_fingertips_in_contact = 0;
  /// Grasp controller only (0 under the servo squeeze): the largest ‖force part‖ (N) and
  /// ‖torque part‖ (N m) of G f* − w_des, the desired wrench the QP could not produce, and the
  /// largest torque-limit excess s of its QP (N m).
  double max_force_residual_n = 0.0;
  double max_torque_residual_n_m = 0.0;
  double max_torque_excess_n_m = 0.0;
};

struct GravityEpisodeResult {
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit, world frame
  bool success = false;
  double max_drift_m = 0.0;
};

struct GraspSimulationResult {
  ShakyPickupResult shaky_pickup;
  std::vector<GravityEpisodeResult> gravity_episodes;  ///< empty when the test is off
  int gravity_successes = 0;
  bool gravity_success = false;  ///< all six episodes succeeded
  /// Fingertips touching the object after the squeeze (shaky-pickup episode).
  int fingertips_in_contact = 0;
  /// Deepest hand–object penetration in MuJoCo at the refined configuration itself, before
  /// anything moves (m, ≥ 0): what the contacts push apart at the start of the closing.
  double initial_penetration_m = 0.0;
  /// Hand links other than the fingertips' touching the object after squeeze and settle.
  int other_links_in_contact = 0;
  /// Object translation during squeeze and settle (a grasp that pushes the object away).
  double squeeze_drift_m = 0.0;
  /// Deepest hand–object penetration in MuJoCo after squeeze and settle (m, ≥ 0): the largest
  /// −dist over the hand–object contacts of the shaky-pickup episode (BODex reports < 1 mm).
  double penetration_m = 0.0;
  std::vector<std::string> warnings;  ///< e.g. from the object geometry, instabilities
  double simulated_time_s = 0.0;
  double wall_time_s = 0.0;
};

/// Polled during a simulation (every ~0.1 s of simulated time); true stops it.
using SimulationStop = std::function<bool()>;

/// Thrown by simulate_grasp() when its SimulationStop asked to stop.
struct SimulationCancelled : std::runtime_error {
  SimulationCancelled() : std::runtime_error("simulation stopped early (cancelled or past its deadline)") {}
};

/// Runs both tests on `scene` (its spec's q* and options). `should_stop` (optional) lets a
/// caller with a deadline end it early: SimulationCancelled.
GraspSimulationResult simulate_grasp(const SimScene& scene, const SimulationStop& should_stop = {});

/// The squeeze phase alone, leaving `data` settled with gravity off (for pictures).
void squeeze_and_settle(const SimScene& scene, mjData& data);

/// Deepest overlap (m, ≥ 0) of each fingertip's link with the object among data's contacts
/// (mj_forward's), one entry per fingertip of the scene's robot.
Eigen::VectorXd fingertip_overlaps(const SimScene& scene, const mjData& data);

/// SimOptions::controller_retract_initial_overlap: `data` (the scene at q*) gets hand joints
/// with no fingertip overlapping the object: each overlapping fingertip backed off along its
/// contact normal by its overlap + 0.1 mm (squeeze_configuration with negative depths, over up
/// to four passes as the linearization allows). The base, an arm and the object stay; ends
/// with mj_forward.
void retract_initial_overlap(const SimScene& scene, mjData& data);

}  // namespace frogger
