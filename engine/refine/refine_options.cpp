#include "refine/refine_options.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "robot/robot_model.hpp"

namespace frogger {
namespace {

[[noreturn]] void reject(const char* field, const std::string& reason, double value) {
  std::ostringstream message;
  message << "RefineOptions." << field << ' ' << reason << ", got " << value;
  throw InputError(message.str());
}

void require_positive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) reject(field, "must be finite and > 0", value);
}

void require_in_range(const char* field, double value, double lower, double upper) {
  if (!(std::isfinite(value) && value >= lower && value <= upper)) {
    std::ostringstream reason;
    reason << "must be in [" << lower << ", " << upper << "]";
    reject(field, reason.str(), value);
  }
}

}  // namespace

const char* to_string(RefineMethod method) {
  switch (method) {
    case RefineMethod::kFrogger: return "frogger";
    case RefineMethod::kWu: return "wu";
  }
  return "unknown";
}

const char* to_string(TorqueReference reference) {
  switch (reference) {
    case TorqueReference::kCenterOfMass: return "com";
    case TorqueReference::kObjectOrigin: return "origin";
  }
  return "unknown";
}

TorqueReference parse_torque_reference(const std::string& name, const std::string& field) {
  if (name == "com") return TorqueReference::kCenterOfMass;
  if (name == "origin") return TorqueReference::kObjectOrigin;
  throw InputError(field + ": '" + name + "' is not a torque reference (valid: com, origin)");
}

void validate_refine_options(const RefineOptions& o) {
  if (o.method != RefineMethod::kFrogger && o.method != RefineMethod::kWu) {
    reject("method", "must be kFrogger or kWu", static_cast<double>(o.method));
  }
  require_positive("friction_coefficient (mu)", o.friction_coefficient);
  if (o.torque_reference != TorqueReference::kCenterOfMass && o.torque_reference != TorqueReference::kObjectOrigin) {
    reject("torque_reference", "must be kCenterOfMass or kObjectOrigin", static_cast<double>(o.torque_reference));
  }
  if (o.pyramid_sides < 3 || o.pyramid_sides > 64) {
    reject("pyramid_sides (ns)", "must be in [3, 64]", o.pyramid_sides);
  }
  if (!(std::isfinite(o.min_normalized_min_weight) && o.min_normalized_min_weight > 0.0 &&
        o.min_normalized_min_weight <= 1.0)) {
    reject("min_normalized_min_weight (l_bar)", "must be in (0, 1] (m*l* <= 1)",
           o.min_normalized_min_weight);
  }
  require_in_range("min_distance (d_min)", o.min_distance, 0.0, 0.1);
  if (o.fingertip_penetration) {
    require_in_range("fingertip_penetration (d_pen)", *o.fingertip_penetration, 0.0, 0.01);
  }
  require_in_range("edge_margin", o.edge_margin, 0.0, 0.02);
  require_positive("activation_distance", o.activation_distance);
  if (o.activation_distance <= o.min_distance) {
    reject("activation_distance", "must exceed min_distance", o.activation_distance);
  }
  require_positive("tolerances.joint_limits", o.tolerances.joint_limits);
  require_positive("tolerances.surface", o.tolerances.surface);
  require_positive("tolerances.collision", o.tolerances.collision);
  require_positive("tolerances.min_weight", o.tolerances.min_weight);
  require_positive("tolerances.force_closure", o.tolerances.force_closure);
  require_positive("tolerances.coupling", o.tolerances.coupling);
  require_positive("tolerances.edge_margin", o.tolerances.edge_margin);
  require_in_range("xtol_rel", o.xtol_rel, 0.0, 1.0);
  require_in_range("xtol_abs", o.xtol_abs, 0.0, 1.0);
  require_in_range("ftol_rel", o.ftol_rel, 0.0, 1.0);
  if (o.max_evaluations < 1) reject("max_evaluations", "must be >= 1", o.max_evaluations);
  if (!(o.solve_time_limit_s > 0.0)) {  // +∞ allowed, NaN rejected
    reject("solve_time_limit_s", "must be > 0 (+inf for none)", o.solve_time_limit_s);
  }
  if (!(o.trial_time_limit_s > 0.0)) {
    reject("trial_time_limit_s", "must be > 0 (+inf for none)", o.trial_time_limit_s);
  }
  if (o.max_solves_per_trial < 0) {
    reject("max_solves_per_trial", "must be >= 0 (0 = unlimited)", o.max_solves_per_trial);
  }
  if (o.hessian_method != HessianMethod::kNone && o.hessian_method != HessianMethod::kSmooth &&
      o.hessian_method != HessianMethod::kPaper) {
    reject("hessian_method", "must be kNone, kSmooth or kPaper",
           static_cast<double>(o.hessian_method));
  }
}

CollisionSettings collision_settings(const RefineOptions& options, const RobotModel& robot) {
  CollisionSettings settings;
  settings.d_min = options.min_distance;
  settings.d_pen = options.fingertip_penetration.value_or(robot.fingertip_penetration());
  settings.activation_distance = options.activation_distance;
  settings.table = options.table;
  return settings;
}

}  // namespace frogger
