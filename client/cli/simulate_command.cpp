#include "simulate_command.hpp"

#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "common/error.hpp"
#include "sim_support.hpp"
#include "trial_json.hpp"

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
};

int run_simulate(SimulateCommandOptions o) {
  try {
    o.sim.run_gravity_test = !o.no_gravity_test;
    validate_sim_options(o.sim);
    const SavedResults saved = load_saved_results(o.results_path, o.robot);
    const ObjectCollisionGeometry geometry = sim_object_geometry(saved.object_spec, *saved.object, saved.scale);
    std::cout << "frogger simulate: robot " << saved.robot->name() << ", object " << saved.object->name() << " ("
              << to_string(geometry.kind) << "), seed " << o.sim.seed << "\n";
    for (const std::string& warning : geometry.warnings) std::cout << "warning: " << warning << "\n";
    std::cout << std::right << std::setw(5) << "trial" << std::setw(7) << "m*l*" << std::setw(9) << "contact"
              << std::setw(8) << "shaky" << std::setw(10) << "moved mm" << std::setw(11) << "turned deg"
              << std::setw(10) << "failed in" << std::setw(10) << "gravity" << std::setw(9) << "wall s\n";
    nlohmann::json records = nlohmann::json::array();
    int simulated = 0, shaky = 0, gravity = 0;
    for (const SavedGrasp& grasp : saved.grasps) {
      if (o.trial >= 0 ? grasp.index != o.trial : (!o.all && !grasp.feasible)) continue;
      const SimScene scene(grasp_scene_spec(saved.robot, saved.object, geometry, saved.X_WO, grasp.q, grasp.R_ref, o.sim));
      const GraspSimulationResult r = simulate_grasp(scene);
      ++simulated;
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
    require(simulated > 0, o.trial >= 0 ? "--trial: no trial " + std::to_string(o.trial) + " in " + o.results_path
                                        : o.results_path + ": no feasible grasp to simulate (use --all)");
    std::cout << "summary: shaky pickup " << shaky << "/" << simulated;
    if (o.sim.run_gravity_test) std::cout << ", six-gravity test " << gravity << "/" << simulated;
    std::cout << "\n";
    if (!o.json_path.empty()) {
      nlohmann::json document;
      document["results"] = o.results_path;
      document["robot"] = saved.robot->name();
      document["object"] = saved.object->name();
      document["object_geometry"] = to_string(geometry.kind);
      document["options"] = sim_options_json(o.sim);
      document["simulations"] = std::move(records);
      document["summary"] = {{"simulated", simulated}, {"shaky_pickup_successes", shaky}, {"gravity_successes", gravity}};
      write_json_file(document, o.json_path, "--json");
      std::cout << "wrote " << o.json_path << "\n";
    }
    return 0;
  } catch (const InputError& e) {
    std::cerr << "frogger simulate: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<SimulateCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "simulate", "Physics check (MuJoCo) of saved grasps: shaky pickup and six-gravity test");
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
  command->callback([o, &exit_status] { exit_status = run_simulate(*o); });
}

}  // namespace frogger::cli
