#pragma once
// RefineOptions: every knob of one grasp refinement (method.md §6) and of the trial loop that
// resamples initial guesses (§6, last paragraph), with the authors' defaults. Lengths in metres,
// times in seconds, angles in radians. validate_refine_options() is the API-boundary check.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "collision/collision_settings.hpp"
#include "object/sdf_query.hpp"

namespace frogger {

class RobotModel;

enum class RefineMethod : std::uint8_t {
  /// FRoGGeR: maximize the min-weight metric l* subject to m·l* ≥ l̄.
  kFrogger,
  /// Wu et al. (CoRL 2022) baseline: no objective, force closure as the equality h_fc(q) = 0.
  kWu,
};

/// "frogger" or "wu".
const char* to_string(RefineMethod method);

/// The point R the torques of the wrenches are taken about (method.md §2: w = [f ; (p − p_OR) × f]).
/// Moving R maps every wrench by the same invertible linear map [f; τ] ↦ [f; τ − c × f], which
/// leaves the min-weight LP's feasible set {w : W w = 0, 1ᵀw = 1} unchanged: l*, its gradient
/// and so FRoGGeR's solutions do not depend on R (checked in test_torque_reference.cpp). What
/// does: Ferrari–Canny ε (a ball in wrench space) and the baseline's h_fc = min ‖G f‖² (+ its
/// regularization), i.e. the Wu baseline's solutions and the reported ε.
enum class TorqueReference : std::uint8_t {
  /// The object's centre of mass (ObjectModel::mass_properties(); the origin for primitives):
  /// the point the object's weight acts at, independent of where the mesh file put O.
  kCenterOfMass,
  /// The origin of the object frame O, as in the paper and the authors' code (for the
  /// reproduction; for a YCB mesh O is an arbitrary point, often far from the object).
  kObjectOrigin,
};

/// "com" or "origin".
const char* to_string(TorqueReference reference);

/// InputError naming `field` unless `name` is "com" or "origin".
TorqueReference parse_torque_reference(const std::string& name, const std::string& field);

/// Tolerances of the final, independent feasibility check at q* (not of the solver's steps).
struct RefineTolerances {
  double joint_limits = 1e-2;   ///< rad or m outside [q_lower, q_upper]
  double surface = 5e-4;        ///< |s(p_i)| of each fingertip contact point (m)
  double collision = 1e-3;      ///< d_k − φ_k (m)
  double min_weight = 1e-5;     ///< l̄ − m·l* (dimensionless), FRoGGeR only
  double force_closure = 1e-5;  ///< h_fc (Wu only)
  double coupling = 1e-6;       ///< |A q + b| per row (rad or m)
  /// r + s(p_i + r n_i) (m) when RefineOptions::edge_margin > 0: a contact may be this much
  /// closer than r to a convex edge (1 mm: twice the surface tolerance, a quarter of r = 4 mm).
  double edge_margin = 1e-3;
};

struct RefineOptions {
  RefineMethod method = RefineMethod::kFrogger;

  // Grasp model.
  double friction_coefficient = 0.7;       ///< μ > 0
  int pyramid_sides = 4;                   ///< ns ≥ 3
  double min_normalized_min_weight = 0.3;  ///< l̄ in (0, 1]: required m·l* (FRoGGeR)
  /// The point torques are taken about in l*, its gradient, ε, h_fc (Wu) and the check at q*.
  TorqueReference torque_reference = TorqueReference::kCenterOfMass;

  // Collision constraints φ_k ≥ d_k.
  double min_distance = 1e-3;           ///< d_min ≥ 0 for every pair but fingertip–object (m)
  /// d_pen in [0, 0.01]: how deep a fingertip link may sink into the object (m). Unset: the
  /// robot's own (RobotModel::fingertip_penetration(), from its hand spec; 3 mm when the spec
  /// has none). RefineScene::options() always holds the value in force.
  std::optional<double> fingertip_penetration;
  double activation_distance = 0.03;    ///< pairs farther apart are inactive (m), > d_min
  /// The plane z = 0 of the world is an obstacle (arm on a table; see table_object_pose()).
  bool table = false;

  /// Edge margin r in [0, 0.02] (m), 0 = off: each contact must admit a ball of radius r tangent
  /// at it inside the object, r + s(p_i + r n_i) ≤ 0 (edge_margin.hpp), which keeps fingertips
  /// at least r from convex edges, rims and tips (the min-weight metric's "edge-seeking").
  double edge_margin = 0.0;

  RefineTolerances tolerances;

  // NLopt LD_SLSQP stopping criteria.
  double xtol_rel = 1e-6;
  double xtol_abs = 1e-6;
  /// Relative change of the objective (−l*) between SLSQP iterations below which the solve
  /// stops; NLopt applies it only once its best point is feasible (0: off).
  double ftol_rel = 0.0;
  int max_evaluations = 1000;
  /// Wall-clock limit of one SLSQP solve (s), +∞ for none. Binding limits make results depend
  /// on machine speed; max_evaluations alone is deterministic.
  double solve_time_limit_s = std::numeric_limits<double>::infinity();

  // Trial loop (generate()).
  /// A trial resamples initial guesses until a feasible grasp or this much wall-clock time (s).
  double trial_time_limit_s = 60.0;
  /// At most this many solves per trial; 0 = unlimited (only the time limit stops a trial).
  int max_solves_per_trial = 0;

  /// How the SDF Hessian (∂n/∂p in the metric's gradient) is computed on mesh objects; kPaper
  /// draws random directions from a generator seeded per solve (see RefineSolveInput::seed).
  HessianMethod hessian_method = HessianMethod::kSmooth;
  /// Seed of a request: trial i of generate_trials() uses candidate_seed(seed, i).
  std::uint64_t seed = 0;
};

/// Throws InputError naming the field ("RefineOptions.friction_coefficient", ...) and the
/// reason unless every option is in range and finite where it must be.
void validate_refine_options(const RefineOptions& options);

/// The collision settings implied by the options (d_min, d_pen, activation, table).
/// The collision settings of `options`; an unset fingertip_penetration is the robot's.
CollisionSettings collision_settings(const RefineOptions& options, const RobotModel& robot);

}  // namespace frogger
