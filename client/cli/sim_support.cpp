#include "sim_support.hpp"

#include <map>
#include <stdexcept>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/convex_piece_files.hpp"
#include "robot/base_pose.hpp"
#include "object_spec.hpp"
#include "robot_spec.hpp"
#include "trial_json.hpp"

namespace frogger::cli {
namespace {

nlohmann::json finite_or_null(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

const nlohmann::json& field(const nlohmann::json& object, const std::string& key, const std::string& where) {
  require(object.is_object() && object.contains(key), where + ": missing field '" + key + "'");
  return object.at(key);
}

Eigen::VectorXd vector_field(const nlohmann::json& value, const std::string& where) {
  require(value.is_array(), where + ": not an array of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(value.size()));
  for (size_t i = 0; i < value.size(); ++i) {
    require(value[i].is_number(), where + ": entry " + std::to_string(i) + " is not a number");
    v[static_cast<Eigen::Index>(i)] = value[i].get<double>();
  }
  return v;
}

Eigen::Vector3d point_field(const nlohmann::json& value, const std::string& where) {
  const Eigen::VectorXd v = vector_field(value, where);
  require(v.size() == 3, where + ": needs 3 numbers");
  return v;
}

}  // namespace

ObjectCollisionGeometry sim_object_geometry(const std::string& spec, const ObjectModel& object, double scale) {
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  std::error_code error;
  const std::vector<BuiltinObjectInfo>& builtins = builtin_objects();
  const bool builtin = std::any_of(builtins.begin(), builtins.end(), [&](const BuiltinObjectInfo& b) { return b.name == spec; });
  if (object.primitive() == nullptr && builtin) {
    pieces = builtin_object_convex_pieces(spec);
    for (ConvexPiece& piece : pieces) {
      for (Eigen::Vector3d& v : piece) v *= scale;
    }
  } else if (object.primitive() == nullptr && std::filesystem::is_regular_file(spec, error)) {
    const std::filesystem::path directory = find_convex_pieces_directory(spec);
    if (!directory.empty()) {
      pieces = load_convex_pieces(directory, scale);
      // Same files, same (sorted) order as load_convex_pieces read them.
      check_convex_pieces_fit_mesh(object.bounding_box(), pieces, convex_piece_files(directory), directory);
    }
  }
  return object_collision_geometry(object, std::move(pieces));
}

SimSceneSpec grasp_scene_spec(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                              ObjectCollisionGeometry geometry, const Eigen::Isometry3d& X_WO,
                              const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref, const SimOptions& options) {
  SimSceneSpec spec;
  spec.table = !robot->has_floating_base();
  spec.robot = std::move(robot);
  spec.object = std::move(object);
  spec.object_geometry = std::move(geometry);
  spec.X_WO = X_WO;
  // Through the API's canonical q and back, as the server's Evaluate receives it: the same
  // numbers there and here, so a grasp gives the same outcome in-process and remotely.
  KinematicsData kinematics(*spec.robot);
  spec.q = configuration_to_q(*spec.robot, kinematics,
                              configuration_from_absolute_q(*spec.robot, absolute_q(*spec.robot, q, R_ref)));
  spec.R_ref = kinematics.R_ref;
  spec.options = options;
  return spec;
}

nlohmann::json simulation_json(const GraspSimulationResult& r) {
  nlohmann::json episodes = nlohmann::json::array();
  for (const GravityEpisodeResult& e : r.gravity_episodes) {
    episodes.push_back({{"direction", {e.direction.x(), e.direction.y(), e.direction.z()}},
                        {"success", e.success},
                        {"max_drift_m", finite_or_null(e.max_drift_m)}});
  }
  const ShakyPickupResult& s = r.shaky_pickup;
  return {{"shaky_pickup",
           {{"success", s.success},
            {"max_translation_m", finite_or_null(s.max_translation_m)},
            {"max_rotation_rad", finite_or_null(s.max_rotation_rad)},
            {"failed_phase", s.failed_phase},
            {"failure_time_s", s.failure_time_s},
            {"min_fingertips_in_contact", s.min_fingertips_in_contact},
            {"max_force_residual_n", finite_or_null(s.max_force_residual_n)},
            {"max_torque_residual_n_m", finite_or_null(s.max_torque_residual_n_m)},
            {"max_torque_excess_n_m", finite_or_null(s.max_torque_excess_n_m)}}},
          {"gravity",
           {{"success", r.gravity_success}, {"successes", r.gravity_successes}, {"episodes", std::move(episodes)}}},
          {"fingertips_in_contact", r.fingertips_in_contact},
          {"other_links_in_contact", r.other_links_in_contact},
          {"squeeze_drift_m", finite_or_null(r.squeeze_drift_m)},
          {"penetration_m", finite_or_null(r.penetration_m)},
          {"initial_penetration_m", finite_or_null(r.initial_penetration_m)},
          {"warnings", r.warnings},
          {"simulated_time_s", r.simulated_time_s},
          {"wall_time_s", r.wall_time_s}};
}

nlohmann::json sim_options_json(const SimOptions& o) {
  return {{"pickup_controller", to_string(o.pickup_controller)},
          {"timestep_s", o.timestep_s},
          {"friction_coefficient", o.friction_coefficient},
          {"contact_dimension", o.contact_dimension},
          {"elliptic_cones", o.elliptic_cones},
          {"impratio", o.impratio},
          {"object_density", o.object_density},
          {"link_density", o.link_density},
          {"joint_stiffness", o.joint_stiffness},
          {"joint_damping", o.joint_damping},
          {"joint_armature", o.joint_armature},
          {"joint_torque_limit", o.joint_torque_limit},
          {"controller_pyramid_edges", o.controller_pyramid_edges},
          {"controller_friction_coefficient", o.controller_friction_coefficient},
          {"controller_min_normal_force_n", o.controller_min_normal_force_n},
          {"controller_light_min_normal_force_n", o.controller_light_min_normal_force_n},
          {"controller_light_object_mass_kg", o.controller_light_object_mass_kg},
          {"controller_min_normal_force_load_factor", o.controller_min_normal_force_load_factor},
          {"controller_position_stiffness", o.controller_position_stiffness},
          {"controller_position_damping", o.controller_position_damping},
          {"controller_rotation_stiffness", o.controller_rotation_stiffness},
          {"controller_rotation_damping", o.controller_rotation_damping},
          {"controller_damp_world_velocity", o.controller_damp_world_velocity},
          {"controller_torque_weight_length_m", o.controller_torque_weight_length_m},
          {"controller_base_acceleration_feedforward", o.controller_base_acceleration_feedforward},
          {"controller_null_stiffness", o.controller_null_stiffness},
          {"controller_null_damping", o.controller_null_damping},
          {"controller_pinv_damping_m", o.controller_pinv_damping_m},
          {"controller_regularization", o.controller_regularization},
          {"controller_torque_slack_penalty", o.controller_torque_slack_penalty},
          {"controller_hand_gravity", o.controller_hand_gravity},
          {"controller_retract_initial_overlap", o.controller_retract_initial_overlap},
          {"squeeze_depth_m", o.squeeze_depth_m},
          {"squeeze_time_s", o.squeeze_time_s},
          {"settle_time_s", o.settle_time_s},
          {"gravity", o.gravity},
          {"gravity_ramp_s", o.gravity_ramp_s},
          {"rest_time_s", o.rest_time_s},
          {"lift_height_m", o.lift_height_m},
          {"lift_time_s", o.lift_time_s},
          {"hold_time_s", o.hold_time_s},
          {"shake_translation_m", o.shake_translation_m},
          {"shake_rotation_rad", o.shake_rotation_rad},
          {"shake_frequencies_hz", o.shake_frequencies_hz},
          {"shake_start_s", o.shake_start_s},
          {"shake_time_s", o.shake_time_s},
          {"shake_fade_s", o.shake_fade_s},
          {"paper_start", o.paper_start},
          {"linear_lift", o.linear_lift},
          {"shake_phases_from_time", o.shake_phases_from_time},
          {"base_trajectory_knots", o.base_trajectory_knots},
          {"base_speed_limit_m_s", o.base_speed_limit_m_s},
          {"base_tracking_frequency_hz", o.base_tracking_frequency_hz},
          {"base_tracking_damping_ratio", o.base_tracking_damping_ratio},
          {"max_translation_m", o.max_translation_m},
          {"max_translation_vertical_only", o.max_translation_vertical_only},
          {"max_rotation_rad", o.max_rotation_rad},
          {"object_table_contact", o.object_table_contact},
          {"gravity_test_time_s", o.gravity_test_time_s},
          {"gravity_test_max_drift_m", o.gravity_test_max_drift_m},
          {"seed", o.seed}};
}

SavedResults load_saved_results(const std::string& path, const std::string& robot_override) {
  std::ifstream stream(path);
  require(stream.good(), path + ": cannot read the results file");
  std::ostringstream text;
  text << stream.rdbuf();
  const nlohmann::json document = parse_json_text(text.str(), path);
  SavedResults saved;
  try {
    const std::string robot = robot_override.empty() ? field(document, "robot", path).get<std::string>() : robot_override;
    saved.robot_spec = robot;
    saved.robot = load_robot_spec(robot, path + ": robot");
    saved.object_spec = field(document, "object_spec", path).get<std::string>();
    const nlohmann::json& options = field(document, "options", path);
    saved.scale = options.value("scale", 1.0);
    saved.object = load_object_spec(saved.object_spec, saved.scale, path + ": object_spec");
    const nlohmann::json& pose = field(document, "X_WO", path);
    const Eigen::Vector3d p_WO = point_field(field(pose, "p_WO", path + ": X_WO"), path + ": X_WO.p_WO");
    const Eigen::VectorXd q_WO = vector_field(field(pose, "q_WO_wxyz", path + ": X_WO"), path + ": X_WO.q_WO_wxyz");
    require(q_WO.size() == 4 && q_WO.norm() > 0.0, path + ": X_WO.q_WO_wxyz: needs a non-zero quaternion");
    saved.X_WO.translation() = p_WO;
    saved.X_WO.linear() = Eigen::Quaterniond(q_WO[0], q_WO[1], q_WO[2], q_WO[3]).normalized().toRotationMatrix();
    // The grasps themselves as every command reads them (grasp_file.hpp).
    require(document.contains("trials"), path + ": trials: missing (a file of `frogger refine --json`)");
    saved.grasps = parse_grasp_file(document, path).grasps;
    for (const SavedGrasp& grasp : saved.grasps) {
      require(grasp.q.size() == saved.robot->nq(),
              path + ": trials[" + std::to_string(grasp.index) + "].q: has " + std::to_string(grasp.q.size()) +
                  " entries, robot '" + saved.robot->name() + "' has nq = " + std::to_string(saved.robot->nq()));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": unexpected content (" + e.what() + ")");
  }
  return saved;
}

void apply_sim_option(SimOptions& options, const std::string& assignment, const std::string& flag) {
  const std::size_t equals = assignment.find('=');
  require(equals != std::string::npos && equals > 0, flag + ": '" + assignment + "' is not NAME=VALUE");
  const std::string name = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  static const std::map<std::string, double SimOptions::*> doubles = {
      {"timestep_s", &SimOptions::timestep_s},
      {"friction_coefficient", &SimOptions::friction_coefficient},
      {"torsional_friction_m", &SimOptions::torsional_friction_m},
      {"impratio", &SimOptions::impratio},
      {"contact_time_constant_s", &SimOptions::contact_time_constant_s},
      {"link_density", &SimOptions::link_density},
      {"joint_damping", &SimOptions::joint_damping},
      {"joint_armature", &SimOptions::joint_armature},
      {"base_weld_time_constant_s", &SimOptions::base_weld_time_constant_s},
      {"squeeze_time_s", &SimOptions::squeeze_time_s},
      {"settle_time_s", &SimOptions::settle_time_s},
      {"gravity_ramp_s", &SimOptions::gravity_ramp_s},
      {"rest_time_s", &SimOptions::rest_time_s},
      {"shake_translation_m", &SimOptions::shake_translation_m},
      {"shake_fade_s", &SimOptions::shake_fade_s},
      {"max_rotation_rad", &SimOptions::max_rotation_rad},
      {"base_speed_limit_m_s", &SimOptions::base_speed_limit_m_s},
      {"base_tracking_frequency_hz", &SimOptions::base_tracking_frequency_hz},
      {"base_tracking_damping_ratio", &SimOptions::base_tracking_damping_ratio},
      {"controller_min_normal_force_n", &SimOptions::controller_min_normal_force_n},
      {"controller_light_min_normal_force_n", &SimOptions::controller_light_min_normal_force_n},
      {"controller_light_object_mass_kg", &SimOptions::controller_light_object_mass_kg},
      {"controller_min_normal_force_load_factor", &SimOptions::controller_min_normal_force_load_factor},
      {"controller_position_stiffness", &SimOptions::controller_position_stiffness},
      {"controller_position_damping", &SimOptions::controller_position_damping},
      {"controller_rotation_stiffness", &SimOptions::controller_rotation_stiffness},
      {"controller_rotation_damping", &SimOptions::controller_rotation_damping},
      {"controller_torque_weight_length_m", &SimOptions::controller_torque_weight_length_m},
      {"controller_null_stiffness", &SimOptions::controller_null_stiffness},
      {"controller_null_damping", &SimOptions::controller_null_damping},
      {"controller_pinv_damping_m", &SimOptions::controller_pinv_damping_m}};
  static const std::map<std::string, bool SimOptions::*> booleans = {
      {"elliptic_cones", &SimOptions::elliptic_cones},
      {"run_gravity_test", &SimOptions::run_gravity_test},
      {"paper_start", &SimOptions::paper_start},
      {"linear_lift", &SimOptions::linear_lift},
      {"shake_phases_from_time", &SimOptions::shake_phases_from_time},
      {"controller_hand_gravity", &SimOptions::controller_hand_gravity},
      {"controller_base_acceleration_feedforward", &SimOptions::controller_base_acceleration_feedforward},
      {"controller_damp_world_velocity", &SimOptions::controller_damp_world_velocity},
      {"controller_retract_initial_overlap", &SimOptions::controller_retract_initial_overlap}};
  static const std::map<std::string, int SimOptions::*> integers = {
      {"contact_dimension", &SimOptions::contact_dimension},
      {"base_trajectory_knots", &SimOptions::base_trajectory_knots}};
  const std::string where = flag + " " + name + ": '" + value + "' ";
  // The whole value must be the number (std::stod / std::stoi throw std::logic_error's
  // invalid_argument or out_of_range on anything else).
  const auto whole = [&](auto convert) {
    std::size_t used = 0;
    decltype(convert(value, &used)) number{};
    try {
      number = convert(value, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    require(used > 0 && used == value.size(), where + "is not a number");
    return number;
  };
  if (const auto d = doubles.find(name); d != doubles.end()) {
    options.*(d->second) = whole([](const std::string& v, std::size_t* used) { return std::stod(v, used); });
  } else if (const auto b = booleans.find(name); b != booleans.end()) {
    require(value == "true" || value == "false", where + "is not true or false");
    options.*(b->second) = value == "true";
  } else if (const auto i = integers.find(name); i != integers.end()) {
    options.*(i->second) = whole([](const std::string& v, std::size_t* used) { return std::stoi(v, used); });
  } else {
    std::string known;
    for (const auto& entry : doubles) known += " " + entry.first;
    for (const auto& entry : booleans) known += " " + entry.first;
    for (const auto& entry : integers) known += " " + entry.first;
    throw InputError(flag + ": '" + name + "' is not a settable SimOptions field (known:" + known + ")");
  }
}

}  // namespace frogger::cli
