#include "sim/sim_options.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"

namespace frogger {
namespace {

void require_positive(double value, const char* field) {
  require(std::isfinite(value) && value > 0.0,
          std::string("SimOptions.") + field + ": must be finite and > 0 (got " + std::to_string(value) + ")");
}

void require_non_negative(double value, const char* field) {
  require(std::isfinite(value) && value >= 0.0,
          std::string("SimOptions.") + field + ": must be finite and >= 0 (got " + std::to_string(value) + ")");
}

}  // namespace

const char* to_string(PickupController controller) {
  switch (controller) {
    case PickupController::kGraspController: return "grasp_controller";
    case PickupController::kServoSqueeze: return "servo_squeeze";
  }
  return "unknown";
}

PickupController parse_pickup_controller(const std::string& name, const std::string& field) {
  if (name == "grasp_controller") return PickupController::kGraspController;
  if (name == "servo_squeeze") return PickupController::kServoSqueeze;
  throw InputError(field + ": '" + name + "' is not a pickup controller (valid: grasp_controller, servo_squeeze)");
}

void validate_sim_options(const SimOptions& o) {
  require(o.pickup_controller == PickupController::kGraspController ||
              o.pickup_controller == PickupController::kServoSqueeze,
          "SimOptions.pickup_controller: not a controller");
  require_positive(o.timestep_s, "timestep_s");
  require(o.timestep_s <= 0.01, "SimOptions.timestep_s: must be <= 0.01 s for stable contacts");
  require_positive(o.friction_coefficient, "friction_coefficient");
  require(o.contact_dimension == 1 || o.contact_dimension == 3 || o.contact_dimension == 4 ||
              o.contact_dimension == 6,
          "SimOptions.contact_dimension: must be 1, 3, 4 or 6 (got " + std::to_string(o.contact_dimension) + ")");
  require_non_negative(o.torsional_friction_m, "torsional_friction_m");
  require(std::isfinite(o.impratio) && o.impratio >= 1.0, "SimOptions.impratio: must be finite and >= 1");
  require_positive(o.contact_time_constant_s, "contact_time_constant_s");
  require(o.contact_time_constant_s >= 2.0 * o.timestep_s - 1e-12,
          "SimOptions.contact_time_constant_s: must be >= 2 timestep_s (MuJoCo's stability limit)");
  require_positive(o.object_density, "object_density");
  require_positive(o.link_density, "link_density");
  require_positive(o.joint_stiffness, "joint_stiffness");
  require_non_negative(o.joint_damping, "joint_damping");
  require_non_negative(o.joint_armature, "joint_armature");
  require_positive(o.joint_torque_limit, "joint_torque_limit");
  require_positive(o.base_weld_time_constant_s, "base_weld_time_constant_s");
  require(o.controller_pyramid_edges >= 3 && o.controller_pyramid_edges <= 16,
          "SimOptions.controller_pyramid_edges: must be in [3, 16] (got " + std::to_string(o.controller_pyramid_edges) +
              ")");
  require_positive(o.controller_friction_coefficient, "controller_friction_coefficient");
  require_non_negative(o.controller_min_normal_force_n, "controller_min_normal_force_n");
  require_non_negative(o.controller_light_min_normal_force_n, "controller_light_min_normal_force_n");
  require_non_negative(o.controller_light_object_mass_kg, "controller_light_object_mass_kg");
  require_non_negative(o.controller_min_normal_force_load_factor, "controller_min_normal_force_load_factor");
  require_non_negative(o.controller_position_stiffness, "controller_position_stiffness");
  require_non_negative(o.controller_position_damping, "controller_position_damping");
  require_non_negative(o.controller_rotation_stiffness, "controller_rotation_stiffness");
  require_non_negative(o.controller_rotation_damping, "controller_rotation_damping");
  require_non_negative(o.controller_torque_weight_length_m, "controller_torque_weight_length_m");
  require_non_negative(o.controller_null_stiffness, "controller_null_stiffness");
  require_non_negative(o.controller_null_damping, "controller_null_damping");
  require_positive(o.controller_pinv_damping_m, "controller_pinv_damping_m");
  require_positive(o.controller_regularization, "controller_regularization");
  require_positive(o.controller_torque_slack_penalty, "controller_torque_slack_penalty");
  require_non_negative(o.squeeze_depth_m, "squeeze_depth_m");
  require(o.squeeze_depth_m <= 0.02, "SimOptions.squeeze_depth_m: must be <= 0.02 m");
  require_positive(o.squeeze_time_s, "squeeze_time_s");
  require_non_negative(o.settle_time_s, "settle_time_s");
  require_non_negative(o.gravity, "gravity");
  require_positive(o.gravity_ramp_s, "gravity_ramp_s");
  require_non_negative(o.lift_height_m, "lift_height_m");
  require_positive(o.lift_time_s, "lift_time_s");
  require_non_negative(o.hold_time_s, "hold_time_s");
  require_non_negative(o.rest_time_s, "rest_time_s");
  require_non_negative(o.shake_translation_m, "shake_translation_m");
  require_non_negative(o.shake_rotation_rad, "shake_rotation_rad");
  for (double f : o.shake_frequencies_hz) require_positive(f, "shake_frequencies_hz");
  require_non_negative(o.shake_start_s, "shake_start_s");
  require_non_negative(o.shake_time_s, "shake_time_s");
  require_non_negative(o.shake_fade_s, "shake_fade_s");
  require(!o.paper_start || o.pickup_controller == PickupController::kGraspController,
          "SimOptions.paper_start: needs pickup_controller = grasp_controller (the paper's start is its controller "
          "at full force from q*)");
  require(o.base_trajectory_knots == 0 || (o.base_trajectory_knots >= 2 && o.base_trajectory_knots <= 100000),
          "SimOptions.base_trajectory_knots: must be 0 (off) or in [2, 100000] (got " +
              std::to_string(o.base_trajectory_knots) + ")");
  require_non_negative(o.base_speed_limit_m_s, "base_speed_limit_m_s");
  require_non_negative(o.base_tracking_frequency_hz, "base_tracking_frequency_hz");
  require(2.0 * 3.14159265358979323846 * o.base_tracking_frequency_hz * o.timestep_s <= 0.5,
          "SimOptions.base_tracking_frequency_hz: 2 pi frequency timestep_s must be <= 0.5 (resolved by the step)");
  require_non_negative(o.base_tracking_damping_ratio, "base_tracking_damping_ratio");
  require_positive(o.max_translation_m, "max_translation_m");
  require_positive(o.max_rotation_rad, "max_rotation_rad");
  require_positive(o.gravity_test_time_s, "gravity_test_time_s");
  require_positive(o.gravity_test_max_drift_m, "gravity_test_max_drift_m");
  const double total = o.squeeze_time_s + o.settle_time_s + o.gravity_ramp_s + o.rest_time_s + o.lift_time_s +
                       o.hold_time_s + o.shake_start_s + o.shake_time_s + 6.0 * o.gravity_test_time_s;
  require(total <= 600.0, "SimOptions: the phases add up to more than 600 s of simulated time");
}

}  // namespace frogger
