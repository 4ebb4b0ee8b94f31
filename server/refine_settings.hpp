#pragma once
// RefineSettings: the validated form of frogger.v1.RefineOptions (method.md §6), with the
// defaults the API documents. Lengths in metres, angles in radians, times in seconds.

#include <cstdint>
#include <optional>

#include "object/sdf_query.hpp"

namespace frogger::server {

enum class RefineMethod : std::uint8_t {
  kFrogger,  ///< maximize the min-weight metric subject to m·l* ≥ l̄
  kWu,       ///< Wu et al. (CoRL 2022) baseline: h_fc(q) = 0, no objective
};

const char* to_string(RefineMethod method);

/// Feasibility tolerances of the final re-validation at q*.
struct FeasibilityTolerances {
  double joint_limits = 1e-2;  ///< rad or m
  double surface = 5e-4;       ///< |s(p_i)|, m
  double collision = 1e-3;     ///< m
  double min_weight = 1e-5;    ///< m·l*, dimensionless
  double coupling = 1e-6;      ///< |A q + b|, rad or m
  double force_closure = 1e-5; ///< |h_fc|
  double edge_margin = 1e-3;   ///< r + s(p + r n), m
};

struct RefineSettings {
  RefineMethod method = RefineMethod::kFrogger;
  double friction_coefficient = 0.7;       ///< μ
  int pyramid_sides = 4;                   ///< ns
  double min_normalized_min_weight = 0.3;  ///< l̄
  double min_distance = 1e-3;              ///< d_min, m
  std::optional<double> fingertip_penetration;  ///< d_pen, m; unset: the robot's (hand spec)
  FeasibilityTolerances tolerances;
  double xtol_rel = 1e-6;
  double xtol_abs = 1e-6;
  int max_evaluations = 1000;
  std::optional<double> solve_time_limit_s;  ///< per SLSQP solve; none: only max_evaluations
  double trial_time_limit_s = 60.0;          ///< per Generate trial
  int max_solves_per_trial = 0;              ///< per Generate trial; 0: only the time limit
  bool table = false;                        ///< the world plane z = 0 is an obstacle
  std::uint64_t seed = 0;
  HessianMethod hessian_method = HessianMethod::kSmooth;
  double edge_margin = 0.0;  ///< r (m), 0: off
  /// Torques about the object's centre of mass (true, the engine's default) or its origin.
  bool torques_about_center_of_mass = true;
};

/// The seed of candidate `index` of a request seeded with `request_seed`: the engine's
/// frogger::candidate_seed (trial_loop.hpp), so that a server result equals the in-process
/// engine's on the same (seed, index), whatever the batching or thread count.
std::uint64_t candidate_seed(std::uint64_t request_seed, std::uint64_t index);

}  // namespace frogger::server
