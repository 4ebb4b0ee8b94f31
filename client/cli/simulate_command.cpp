#include "simulate_command.hpp"

#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "sim_support.hpp"
#include "trial_json.hpp"
#ifdef FROGGER_REMOTE_MODE
#include "remote_connection.hpp"
#include "remote_models.hpp"
#endif

namespace frogger::cli {
namespace {

struct SimulateCommandOptions {
  std::string results_path;
  std::string robot;
  int trial = -1;
  bool all = false;
  std::string json_path;
  SimOptions sim;
  bool no_gravity_test = false;
  std::string pickup_controller = to_string(SimOptions{}.pickup_controller);
#ifdef FROGGER_REMOTE_MODE
  RemoteConnection connection;  // --server: simulate on a frogger server (Evaluate)
#endif
};

struct SimulatedGrasp {
  const SavedGrasp* grasp = nullptr;
  GraspSimulationResult result;
};

// The grasps the options select: one trial, every trial (--all) or the feasible ones.
std::vector<const SavedGrasp*> selected_grasps(const SimulateCommandOptions& o, const SavedResults& saved) {
  std::vector<const SavedGrasp*> selected;
  for (const SavedGrasp& grasp : saved.grasps) {
    if (o.trial >= 0 ? grasp.index != o.trial : (!o.all && !grasp.feasible)) continue;
    selected.push_back(&grasp);
  }
  require(!selected.empty(), o.trial >= 0 ? "--trial: no trial " + std::to_string(o.trial) + " in " + o.results_path
                                          : o.results_path + ": no feasible grasp to simulate (use --all)");
  return selected;
}

std::vector<SimulatedGrasp> simulate_locally(const SimulateCommandOptions& o, const SavedResults& saved,
                                             const std::vector<const SavedGrasp*>& grasps, std::string& geometry_kind,
                                             std::vector<std::string>& warnings) {
  const ObjectCollisionGeometry geometry = sim_object_geometry(saved.object_spec, *saved.object, saved.scale);
  geometry_kind = to_string(geometry.kind);
  warnings = geometry.warnings;
  std::vector<SimulatedGrasp> simulated;
  for (const SavedGrasp* grasp : grasps) {
    const SimScene scene(grasp_scene_spec(saved.robot, saved.object, geometry, saved.X_WO, grasp->q, grasp->R_ref, o.sim));
    simulated.push_back({grasp, simulate_grasp(scene)});
  }
  return simulated;
}

#ifdef FROGGER_REMOTE_MODE
// The engine's result from the API's (the inverse of the server's conversion).
GraspSimulationResult from_proto(const v1::SimulationResult& r) {
  GraspSimulationResult result;
  result.shaky_pickup.success = r.shaky_pickup_success();
  result.shaky_pickup.max_translation_m = r.max_translation();
  result.shaky_pickup.max_rotation_rad = r.max_rotation();
  result.shaky_pickup.failed_phase = r.failed_phase();
  result.shaky_pickup.failure_time_s = r.failure_time();
  for (const v1::GravityEpisode& e : r.gravity_episodes()) {
    GravityEpisodeResult& episode = result.gravity_episodes.emplace_back();
    episode.direction = Eigen::Vector3d(e.direction().x(), e.direction().y(), e.direction().z());
    episode.success = e.success();
    episode.max_drift_m = e.max_drift();
  }
  result.gravity_successes = static_cast<int>(r.gravity_successes());
  result.gravity_success = r.gravity_success();
  result.fingertips_in_contact = static_cast<int>(r.fingertips_in_contact());
  result.squeeze_drift_m = r.squeeze_drift();
  result.penetration_m = r.penetration();
  result.initial_penetration_m = r.initial_penetration();
  result.other_links_in_contact = static_cast<int>(r.other_links_in_contact());
  result.shaky_pickup.min_fingertips_in_contact = static_cast<int>(r.min_fingertips_in_contact());
  result.shaky_pickup.max_force_residual_n = r.max_force_residual();
  result.shaky_pickup.max_torque_residual_n_m = r.max_torque_residual();
  result.shaky_pickup.max_torque_excess_n_m = r.max_torque_excess();
  result.warnings.assign(r.warnings().begin(), r.warnings().end());
  result.simulated_time_s = r.simulated_time();
  result.wall_time_s = r.wall_time();
  return result;
}

// One Evaluate request with the physics check for every selected grasp.
std::vector<SimulatedGrasp> simulate_remotely(const SimulateCommandOptions& o, const SavedResults& saved,
                                              const std::vector<const SavedGrasp*>& grasps, std::string& geometry_kind) {
  Client client(client_options(o.connection));
  v1::EvaluateRequest request;
  request.set_robot_id(remote_robot_id(client, saved.robot_spec));
  request.set_object_id(remote_object_id(client, saved.object_spec, saved.scale));
  fill_pose(saved.X_WO, request.mutable_object_pose());
  request.mutable_options()->set_table(!saved.robot->has_floating_base());
  v1::SimulationOptions* sim = request.mutable_simulation();
  sim->set_seed(o.sim.seed);
  sim->set_friction_coefficient(o.sim.friction_coefficient);
  sim->set_squeeze_depth(o.sim.squeeze_depth_m);
  sim->set_joint_stiffness(o.sim.joint_stiffness);
  sim->set_gravity_test(o.sim.run_gravity_test);
  sim->set_pickup_controller(to_string(o.sim.pickup_controller));
  for (const SavedGrasp* grasp : grasps) {
    const std::vector<double> q = canonical_q(*saved.robot, grasp->q, grasp->R_ref);
    request.add_grasps()->mutable_q()->mutable_values()->Assign(q.begin(), q.end());
  }
  const std::vector<v1::GraspResult> results = client.evaluate(request);
  std::vector<SimulatedGrasp> simulated;
  for (std::size_t i = 0; i < results.size(); ++i) {
    simulated.push_back({grasps[i], from_proto(results[i].simulation())});
    geometry_kind = results[i].simulation().object_geometry();
  }
  return simulated;
}
#endif

int run_simulate(SimulateCommandOptions o) {
  try {
    o.sim.run_gravity_test = !o.no_gravity_test;
    o.sim.pickup_controller = parse_pickup_controller(o.pickup_controller, "--pickup-controller");
    validate_sim_options(o.sim);
    const SavedResults saved = load_saved_results(o.results_path, o.robot);
    const std::vector<const SavedGrasp*> grasps = selected_grasps(o, saved);
    std::string geometry;
    std::vector<std::string> warnings;
    std::vector<SimulatedGrasp> simulated;
    bool remote = false;
#ifdef FROGGER_REMOTE_MODE
    remote = !o.connection.server.empty();
    if (remote) simulated = simulate_remotely(o, saved, grasps, geometry);
#endif
    if (!remote) simulated = simulate_locally(o, saved, grasps, geometry, warnings);
    std::cout << "frogger simulate: robot " << saved.robot->name() << ", object " << saved.object->name() << " ("
              << geometry << "), seed " << o.sim.seed << (remote ? ", on the server" : ", in-process") << "\n";
    for (const std::string& warning : warnings) std::cout << "warning: " << warning << "\n";
    std::cout << std::right << std::setw(5) << "trial" << std::setw(7) << "m*l*" << std::setw(9) << "contact"
              << std::setw(8) << "shaky" << std::setw(10) << "moved mm" << std::setw(11) << "turned deg"
              << std::setw(10) << "failed in" << std::setw(10) << "gravity" << std::setw(9) << "wall s\n";
    nlohmann::json records = nlohmann::json::array();
    int shaky = 0, gravity = 0;
    for (const SimulatedGrasp& s : simulated) {
      const SavedGrasp& grasp = *s.grasp;
      const GraspSimulationResult& r = s.result;
      shaky += r.shaky_pickup.success ? 1 : 0;
      gravity += r.gravity_success ? 1 : 0;
      std::cout << std::setw(5) << grasp.index << std::setw(7) << std::fixed << std::setprecision(3) << grasp.l_norm
                << std::setw(9) << r.fingertips_in_contact << std::setw(8) << (r.shaky_pickup.success ? "yes" : "no")
                << std::setw(10) << std::setprecision(1) << 1e3 * r.shaky_pickup.max_translation_m << std::setw(11)
                << r.shaky_pickup.max_rotation_rad * 180.0 / 3.14159265358979 << std::setw(10)
                << (r.shaky_pickup.failed_phase.empty() ? "-" : r.shaky_pickup.failed_phase) << std::setw(8)
                << (o.sim.run_gravity_test ? std::to_string(r.gravity_successes) + "/6" : "-") << std::setw(9)
                << std::setprecision(2) << r.wall_time_s << "\n";
      nlohmann::json record = simulation_json(r);
      record["trial"] = grasp.index;
      record["feasible"] = grasp.feasible;
      records.push_back(std::move(record));
    }
    const int count = static_cast<int>(simulated.size());
    std::cout << "summary: shaky pickup " << shaky << "/" << count;
    if (o.sim.run_gravity_test) std::cout << ", six-gravity test " << gravity << "/" << count;
    std::cout << "\n";
    if (!o.json_path.empty()) {
      nlohmann::json document;
      document["results"] = o.results_path;
      document["robot"] = saved.robot->name();
      document["object"] = saved.object->name();
      document["object_geometry"] = geometry;
      document["where"] = remote ? "server" : "in-process";
      document["options"] = sim_options_json(o.sim);
      document["simulations"] = std::move(records);
      document["summary"] = {{"simulated", count}, {"shaky_pickup_successes", shaky}, {"gravity_successes", gravity}};
      write_json_file(document, o.json_path, "--json");
      std::cout << "wrote " << o.json_path << "\n";
    }
    return 0;
#ifdef FROGGER_REMOTE_MODE
  } catch (const ClientError& e) {
    std::cerr << "frogger simulate: server error: " << e.what() << "\n";
    return 1;
#endif
  } catch (const InputError& e) {
    std::cerr << "frogger simulate: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<SimulateCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "simulate", "Physics check (MuJoCo) of saved grasps: shaky pickup and six-gravity test; --server: on a frogger server");
  command->add_option("results", o->results_path, "JSON written by `frogger refine --json`")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--robot", o->robot, "Robot to use instead of the one recorded (name or .hand.json)");
  command->add_option("--trial", o->trial, "Only this trial (default: every feasible one)")->check(CLI::NonNegativeNumber);
  command->add_flag("--all", o->all, "Also simulate infeasible trials");
  command->add_option("--json", o->json_path, "Write every outcome to this JSON file");
  command->add_option("--seed", o->sim.seed, "Seed of the shake phases")->capture_default_str();
  command->add_option("--mu", o->sim.friction_coefficient, "Friction coefficient in the simulator")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--squeeze", o->sim.squeeze_depth_m, "Squeeze depth (m)")->capture_default_str();
  command->add_option("--kp", o->sim.joint_stiffness, "Joint servo stiffness (N m/rad)")->capture_default_str();
  command->add_flag("--no-gravity-test", o->no_gravity_test, "Skip the six-gravity test");
  command->add_option("--pickup-controller", o->pickup_controller,
                      "How the hand holds the object: grasp_controller (the paper's) or servo_squeeze")
      ->capture_default_str();
#ifdef FROGGER_REMOTE_MODE
  add_remote_options(*command, o->connection, /*server_optional=*/true);
#endif
  command->callback([o, &exit_status] { exit_status = run_simulate(*o); });
}

}  // namespace frogger::cli
