// frogger-bench: reproduces Table I of the FRoGGeR paper (method.md §9) — every method on every
// object, N trials of the sample → refine loop each, in the paper's setting for the robot
// (floating hand: object at the origin; arm: object on the table 0.7 m in front of the base).
//
//   frogger-bench --robot allegro_rh --objects builtin --trials 20 --methods frogger,wu
//                 --seed 0 --time-limit 60 --threads 1 --json table1.json [--simulate] [--render DIR]
//                 [--edge-margin R]
//
// --simulate adds the pick-success columns (MuJoCo shaky pickup and six-gravity test of every
// converged trial's grasp); --render DIR writes DIR/<object>_<method>.png of the grasp with
// the highest m·l* per object and method. Both need a build with MuJoCo.
//
// Exit status 0 when it ran, 2 for bad input.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_objects.hpp"
#include "common/error.hpp"
#include "grasp_setting.hpp"
#include "refine/trial_loop.hpp"
#include "robot_spec.hpp"
#include "table1_statistics.hpp"
#include "trial_json.hpp"
#ifdef FROGGER_WITH_SIM
#include "sim_support.hpp"
#endif
#ifdef FROGGER_WITH_RENDER
#include "sim/grasp_renderer.hpp"
#endif

namespace {

using namespace frogger;

struct BenchOptions {
  std::string robot = "allegro_rh";
  std::string objects = "builtin";
  int trials = 20;
  std::string methods = "frogger,wu";
  std::uint64_t seed = 0;
  double time_limit_s = 60.0;
  int max_solves = 0;
  int threads = 1;
  double friction_coefficient = RefineOptions{}.friction_coefficient;
  double scale = 1.0;
  std::string hessian = "smooth";
  double edge_margin = 0.0;  // RefineOptions::edge_margin (m), 0: off
  std::string json_path;
  bool simulate = false;
  std::uint64_t sim_seed = 0;
  std::string pickup_controller = "grasp_controller";  // SimOptions::pickup_controller
  std::string render_dir;
};

#ifdef FROGGER_WITH_SIM
// The physics check of every converged trial, on the bench's threads. MuJoCo's XML compiler
// is not documented as thread-safe: scenes are compiled one at a time, then simulated in
// parallel (each on its own model and data).
std::vector<nlohmann::json> simulate_trials(const RobotModelPtr& robot, const bench::BenchObject& object,
                                            const ObjectCollisionGeometry& geometry, const Eigen::Isometry3d& X_WO,
                                            const std::vector<TrialResult>& trials, const SimOptions& options,
                                            int num_threads, std::vector<bench::PickOutcome>& outcomes) {
  std::vector<nlohmann::json> results(trials.size());
  outcomes.assign(trials.size(), {});
  std::mutex compile_mutex;
  std::atomic<size_t> next{0};
  const auto worker = [&] {
    for (size_t i = next++; i < trials.size(); i = next++) {
      if (!trials[i].feasible) continue;
      std::unique_ptr<SimScene> scene;
      {
        const std::lock_guard<std::mutex> lock(compile_mutex);
        scene = std::make_unique<SimScene>(cli::grasp_scene_spec(robot, object.model, geometry, X_WO, trials[i].result.q,
                                                                 trials[i].result.R_ref, options));
      }
      const GraspSimulationResult r = simulate_grasp(*scene);
      outcomes[i] = {true, r.shaky_pickup.success, r.gravity_success};
      results[i] = cli::simulation_json(r);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < num_threads; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
  return results;
}
#endif

#ifdef FROGGER_WITH_RENDER
void render_best(const RobotModelPtr& robot, const bench::BenchObject& object, const ObjectCollisionGeometry& geometry,
                 const Eigen::Isometry3d& X_WO, const std::vector<TrialResult>& trials, const std::string& method,
                 const std::string& directory) {
  const TrialResult* best = nullptr;
  for (const TrialResult& trial : trials) {
    if (!trial.feasible) continue;
    if (best == nullptr ||
        trial.result.evaluation.normalized_min_weight > best->result.evaluation.normalized_min_weight) {
      best = &trial;
    }
  }
  if (best == nullptr) return;
  SimSceneSpec spec = cli::grasp_scene_spec(robot, object.model, geometry, X_WO, best->result.q, best->result.R_ref, {});
  spec.offscreen_width = 480;
  spec.offscreen_height = 360;
  const SimScene scene(spec);
  MjDataPtr data = scene.make_data();
  const GraspEvaluation& e = best->result.evaluation;
  const std::filesystem::path path = std::filesystem::path(directory) / (object.name + "_" + method + ".png");
  write_png(render_grasp(scene, *data, X_WO * e.contact_points_O, X_WO.linear() * e.contact_normals_O), path);
}
#endif

HessianMethod parse_hessian(const std::string& name) {
  if (name == "smooth") return HessianMethod::kSmooth;
  if (name == "paper") return HessianMethod::kPaper;
  throw InputError("--hessian: '" + name + "' is not a Hessian method (valid: smooth, paper)");
}

RefineMethod parse_method(const std::string& name) {
  if (name == "frogger") return RefineMethod::kFrogger;
  if (name == "wu") return RefineMethod::kWu;
  throw InputError("--methods: '" + name + "' is not a method (valid: frogger, wu)");
}

std::vector<std::string> split_methods(const std::string& list) {
  std::vector<std::string> methods;
  std::stringstream stream(list);
  std::string item;
  while (std::getline(stream, item, ',')) {
    parse_method(item);
    methods.push_back(item);
  }
  require(!methods.empty(), "--methods: give at least one of frogger, wu");
  return methods;
}

int run_bench(const BenchOptions& o) {
  const std::vector<std::string> methods = split_methods(o.methods);
  const HessianMethod hessian = parse_hessian(o.hessian);
  const RobotModelPtr robot = cli::load_robot_spec(o.robot, "--robot");
  const std::vector<bench::BenchObject> objects = bench::load_bench_objects(o.objects, o.scale);
#ifndef FROGGER_WITH_SIM
  require(!o.simulate, "--simulate: this frogger-bench was built without MuJoCo (FROGGER_WITH_MUJOCO)");
#endif
#ifndef FROGGER_WITH_RENDER
  require(o.render_dir.empty(), "--render: this frogger-bench was built without the offscreen renderer");
#else
  if (!o.render_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(o.render_dir, error);
    require(std::filesystem::is_directory(o.render_dir), "--render: cannot create directory '" + o.render_dir + "'");
  }
#endif
#ifdef FROGGER_WITH_SIM
  SimOptions sim_options;
  sim_options.seed = o.sim_seed;
  sim_options.friction_coefficient = o.friction_coefficient;
  sim_options.pickup_controller = parse_pickup_controller(o.pickup_controller, "--pickup-controller");
#endif

  std::cerr << "frogger-bench: robot " << robot->name() << ", " << objects.size() << " object(s), "
            << o.trials << " trial(s) each, methods " << o.methods << ", seed " << o.seed << ", time limit "
            << o.time_limit_s << " s, edge margin " << o.edge_margin << " m, " << o.threads << " thread(s)\n";
  std::vector<bench::BenchRecord> records;
  std::vector<std::string> object_names;
  nlohmann::json trial_records = nlohmann::json::array();
  const auto start = std::chrono::steady_clock::now();
  for (const bench::BenchObject& object : objects) {
    object_names.push_back(object.name);
#ifdef FROGGER_WITH_SIM
    const bool need_geometry = o.simulate || !o.render_dir.empty();
    const ObjectCollisionGeometry geometry =
        need_geometry ? cli::sim_object_geometry(object.source, *object.model, o.scale) : ObjectCollisionGeometry{};
    if (need_geometry) {
      for (const std::string& warning : geometry.warnings) std::cerr << "  " << object.name << ": " << warning << "\n";
    }
#endif
    for (const std::string& method : methods) {
      RefineOptions options;
      options.method = parse_method(method);
      options.friction_coefficient = o.friction_coefficient;
      options.hessian_method = hessian;
      options.trial_time_limit_s = o.time_limit_s;
      options.max_solves_per_trial = o.max_solves;
      options.edge_margin = o.edge_margin;
      // The same seed for every (object, method): both methods start from the same guesses.
      options.seed = o.seed;
      const cli::GraspSetting setting = cli::make_grasp_setting(robot, object.model, options);
      const std::vector<TrialResult> trials = generate_trials(setting.scene, *setting.sampler, o.trials, o.threads);
      std::vector<bench::PickOutcome> picks(trials.size());
      std::vector<nlohmann::json> simulations(trials.size());
#ifdef FROGGER_WITH_SIM
      if (o.simulate) {
        simulations = simulate_trials(robot, object, geometry, setting.scene->X_WO(), trials, sim_options, o.threads, picks);
      }
#endif
#ifdef FROGGER_WITH_RENDER
      if (!o.render_dir.empty()) render_best(robot, object, geometry, setting.scene->X_WO(), trials, method, o.render_dir);
#endif
      int converged = 0, shaky = 0, gravity = 0;
      for (std::size_t i = 0; i < trials.size(); ++i) {
        converged += trials[i].feasible ? 1 : 0;
        shaky += picks[i].shaky_pickup ? 1 : 0;
        gravity += picks[i].gravity ? 1 : 0;
        nlohmann::json record = cli::trial_json(*robot, trials[i]);
        record["object"] = object.name;
        record["method"] = method;
        record["trial"] = i;
        record["converged"] = trials[i].feasible;
        if (picks[i].simulated) record["simulation"] = std::move(simulations[i]);
        trial_records.push_back(std::move(record));
        records.push_back({object.name, method, trials[i], picks[i]});
      }
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "  " << object.name << " / " << method << ": " << converged << "/" << trials.size() << " converged";
      if (o.simulate) std::cerr << ", pick shaky " << shaky << ", 6-gravity " << gravity;
      std::cerr << " (" << elapsed << " s elapsed)\n";
    }
  }

  const std::vector<bench::Table1Row> rows = bench::table1_rows(records, methods, object_names);
  std::cout << "robot " << robot->name() << ", objects " << o.objects << ", " << o.trials
            << " trials per object, seed " << o.seed << ", time limit " << o.time_limit_s << " s, edge margin "
            << o.edge_margin << " m, " << o.threads << " thread(s)\n";
  bench::print_table1(rows, std::cout);

  if (!o.json_path.empty()) {
    nlohmann::json summary, per_object;
    for (const bench::Table1Row& row : rows) {
      if (row.object == "overall") {
        summary[row.method] = bench::row_json(row);
      } else {
        per_object[row.method][row.object] = bench::row_json(row);
      }
    }
    nlohmann::json document;
    document["robot"] = robot->name();
    document["objects"] = object_names;
    document["object_sources"] = nlohmann::json::array();
    for (const bench::BenchObject& object : objects) document["object_sources"].push_back(object.source);
    document["methods"] = methods;
    document["coordinate_names"] = robot->coordinate_names();
    document["options"] = {{"trials", o.trials},     {"seed", o.seed},
                           {"time_limit_s", o.time_limit_s}, {"max_solves_per_trial", o.max_solves},
                           {"threads", o.threads},   {"friction_coefficient", o.friction_coefficient},
                           {"scale", o.scale},       {"table", !robot->has_floating_base()},
                           {"edge_margin", o.edge_margin}, {"hessian", o.hessian}};
#ifdef FROGGER_WITH_SIM
    if (o.simulate) document["options"]["simulation"] = cli::sim_options_json(sim_options);
#endif
    document["definitions"] = bench::table1_definitions(o.simulate);
    document["summary"] = summary;
    document["per_object"] = per_object;
    document["trials"] = std::move(trial_records);
    cli::write_json_file(document, o.json_path, "--json");
    std::cerr << "wrote " << o.json_path << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"frogger-bench: Table I of the FRoGGeR paper (converged %, eps, m*l*, times)"};
  BenchOptions options;
  app.add_option("--robot", options.robot, "Builtin robot name or a .hand.json path")->capture_default_str();
  app.add_option("--objects", options.objects,
                 "builtin | builtin:name,... | DIR (<name>/<name>[_clean].obj or flat meshes) | mesh file")
      ->capture_default_str();
  app.add_option("--trials", options.trials, "Trials per object and method")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--methods", options.methods, "Comma-separated: frogger, wu")->capture_default_str();
  app.add_option("--seed", options.seed, "Seed (trial i uses candidate_seed(seed, i))")->capture_default_str();
  app.add_option("--time-limit", options.time_limit_s, "Wall-clock limit of one trial (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-solves", options.max_solves, "At most this many solves per trial (0: no limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--threads", options.threads, "Worker threads")->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--mu", options.friction_coefficient, "Friction coefficient")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--scale", options.scale, "Multiply mesh lengths by this")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--hessian", options.hessian,
                 "SDF Hessian on mesh objects: smooth (interpolated normals) or paper (seeded random estimate)")
      ->capture_default_str();
  app.add_option("--edge-margin", options.edge_margin,
                 "Keep every contact this far (m) from convex edges and tips: a ball of this radius tangent "
                 "at the contact must fit inside the object (0: off, at most 0.02)")
      ->check(CLI::Range(0.0, 0.02))
      ->capture_default_str();
  app.add_option("--json", options.json_path, "Write every trial and the summary to this JSON file");
  app.add_flag("--simulate", options.simulate,
               "Pick success: MuJoCo shaky pickup and six-gravity test of every converged grasp");
  app.add_option("--sim-seed", options.sim_seed, "Seed of the simulated shake phases")->capture_default_str();
  app.add_option("--pickup-controller", options.pickup_controller,
                 "How the simulated hand holds the object: grasp_controller (the paper's) or servo_squeeze")
      ->capture_default_str();
  app.add_option("--render", options.render_dir, "Write DIR/<object>_<method>.png of the best grasp per object");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "frogger-bench: error: " << e.what() << "\n";
    return 2;
  }
  try {
    return run_bench(options);
  } catch (const InputError& e) {
    std::cerr << "frogger-bench: error: " << e.what() << "\n";
    return 2;
  }
}
