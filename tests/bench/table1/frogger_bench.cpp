// frogger-bench: reproduces Table I of the FRoGGeR paper (method.md §9) — every method on every
// object, N trials of the sample → refine loop each, in the paper's setting for the robot
// (floating hand: object at the origin; arm: object on the table 0.7 m in front of the base).
//
//   frogger-bench --robot allegro_rh --objects builtin --trials 20 --methods frogger,wu
//                 --seed 0 --time-limit 60 --threads 1 --json table1.json [--simulate] [--render DIR]
//                 [--edge-margin R] [--fingertip-penetration D] [--squeeze-time S] [--object-table-contact]
//                 [--retract-initial-overlap true|false] [--sim-option NAME=VALUE ...]
//
// --simulate adds the pick-success columns (MuJoCo shaky pickup and six-gravity test of every
// converged trial's grasp); --render DIR writes DIR/<object>_<method>.png of the grasp with
// the highest m·l* per object and method. Both need a build with MuJoCo. --sim-option sets one
// numeric or boolean SimOptions field by name (repeatable; for ablations). Each converged
// trial's record carries its contacts' edge-margin values at r = 4 mm ("edge_margin_4mm") and,
// simulated, the simulation's diagnostics; classify_failures.py sorts the drops by cause.
//
// One object's or one trial's failure does not end the run: a mesh in the --objects directory
// that does not load, a scene that cannot be built, a trial whose refinement throws, a grasp
// whose simulation scene MuJoCo rejects — each is recorded with its stage and reason (stderr,
// the "failures" of the JSON report, a line of the JSON-lines stream) and the run goes on. No
// exception leaves a worker thread. Results are streamed as they come to --jsonl (default:
// the --json path with an "l" appended): one line per trial ({"type": "trial", ...}, the same
// record as in the report's "trials"), one per failure ({"type": "failure", ...}), and the
// summary last ({"type": "summary", ...}), each flushed.
//
// Exit status 0 when it ran (even with recorded failures), 2 for bad input.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_objects.hpp"
#include "common/error.hpp"
#include "grasp_setting.hpp"
#include "refine/edge_margin.hpp"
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
  double min_normalized_min_weight = RefineOptions{}.min_normalized_min_weight;  // l̄
  double scale = 1.0;
  std::string hessian = "smooth";
  double edge_margin = 0.0;  // RefineOptions::edge_margin (m), 0: off
  double ftol_rel = RefineOptions{}.ftol_rel;  // NLopt stopping rule on −l* (0: off)
  std::string torque_reference = to_string(RefineOptions{}.torque_reference);  // com | origin
  std::string json_path;
  std::string jsonl_path;
  bool simulate = false;
  std::uint64_t sim_seed = 0;
  std::string pickup_controller = "grasp_controller";  // SimOptions::pickup_controller
  std::string render_dir;
  std::optional<double> fingertip_penetration;  // d_pen (m); unset: the robot's (hand spec)
#ifdef FROGGER_WITH_SIM
  double squeeze_time_s = SimOptions{}.squeeze_time_s;
  bool object_table_contact = SimOptions{}.object_table_contact;
  bool retract_initial_overlap = SimOptions{}.controller_retract_initial_overlap;
  std::vector<std::string> sim_settings;  // --sim-option NAME=VALUE
#endif
};

// The reason of the exception in flight (inside a catch block).
std::string current_exception_reason() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

// A failure recorded by the run: where (object, method, trial when known), at which stage
// ("load", "collision_geometry", "scene", "refine", "simulate", "render") and why.
nlohmann::json failure_json(const std::string& object, const std::string& method, std::optional<std::size_t> trial,
                            const std::string& stage, const std::string& reason) {
  nlohmann::json json = {{"object", object}, {"stage", stage}, {"reason", reason}};
  if (!method.empty()) json["method"] = method;
  if (trial) json["trial"] = *trial;
  return json;
}

// The JSON-lines stream (optional) and the failures of the run; safe to use from every thread.
class ResultLog {
 public:
  explicit ResultLog(const std::string& path) {
    if (path.empty()) return;
    stream_.open(path, std::ios::out | std::ios::trunc);
    require(stream_.good(), "--jsonl: cannot open '" + path + "' for writing");
  }

  void trial(nlohmann::json record) {
    record["type"] = "trial";
    write(record);
  }

  void failure(nlohmann::json failure) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::cerr << "  FAILED " << failure["object"].get<std::string>();
    if (failure.contains("method")) std::cerr << " / " << failure["method"].get<std::string>();
    if (failure.contains("trial")) std::cerr << " trial " << failure["trial"].get<std::size_t>();
    std::cerr << " (" << failure["stage"].get<std::string>() << "): " << failure["reason"].get<std::string>()
              << "\n";
    failures_.push_back(failure);
    failure["type"] = "failure";
    write_locked(failure);
  }

  void summary(nlohmann::json summary) {
    summary["type"] = "summary";
    write(summary);
  }

  const nlohmann::json& failures() const { return failures_; }

 private:
  void write(const nlohmann::json& line) {
    const std::lock_guard<std::mutex> lock(mutex_);
    write_locked(line);
  }
  void write_locked(const nlohmann::json& line) {
    if (!stream_.is_open()) return;
    stream_ << line.dump() << '\n';
    stream_.flush();
  }

  std::mutex mutex_;
  std::ofstream stream_;
  nlohmann::json failures_ = nlohmann::json::array();
};

// One trial of one method on one object, as the bench reports it.
struct BenchTrial {
  TrialResult trial;
  std::string error;  // the refinement threw: why
  bench::PickOutcome pick;
  nlohmann::json simulation;  // null unless simulated
};

// What the physics check needs of an object (FROGGER_WITH_SIM builds only).
struct SimulationContext {
  RobotModelPtr robot;
  const bench::BenchObject* object = nullptr;
#ifdef FROGGER_WITH_SIM
  const ObjectCollisionGeometry* geometry = nullptr;
  const SimOptions* options = nullptr;
#endif
};

#ifdef FROGGER_WITH_SIM
// The physics check of one converged trial's grasp. MuJoCo's XML compiler is not documented as
// thread-safe: scenes are compiled one at a time (compile_mutex), then simulated in parallel
// (each on its own model and data).
void simulate_trial(const SimulationContext& context, const Eigen::Isometry3d& X_WO, std::mutex& compile_mutex,
                    BenchTrial& out) {
  std::unique_ptr<SimScene> scene;
  {
    const std::lock_guard<std::mutex> lock(compile_mutex);
    scene = std::make_unique<SimScene>(cli::grasp_scene_spec(context.robot, context.object->model, *context.geometry,
                                                             X_WO, out.trial.result.q, out.trial.result.R_ref,
                                                             *context.options));
  }
  const GraspSimulationResult r = simulate_grasp(*scene);
  out.pick = {true, true, r.shaky_pickup.success, r.gravity_success, {}};
  out.simulation = cli::simulation_json(r);
}
#endif

// Trials 0..n−1 of one (object, method) on `num_threads` threads, each with its own
// workspaces: trial i is run_trial(candidate_seed(seed, i)), as generate_trials() does, so
// results do not depend on the thread count. Each trial is refined, then (with a simulation
// context) simulated when it converged, then handed to `done` — from the worker thread, in
// completion order. Every exception is caught and recorded on its trial: none leaves a thread.
std::vector<BenchTrial> run_trials(const RefineScenePtr& scene, const HeuristicSampler& sampler, int num_trials,
                                   int num_threads, const SimulationContext* simulation,
                                   const std::function<void(std::size_t, const BenchTrial&)>& done) {
  std::vector<BenchTrial> results(static_cast<std::size_t>(num_trials));
  std::atomic<int> next{0};
  std::mutex compile_mutex;
  const auto worker = [&]() noexcept {
    std::optional<RefineWorkspace> workspace;
    std::optional<SamplerWorkspace> sampler_workspace;
    std::string setup_error;
    try {
      workspace.emplace(scene);
      sampler_workspace.emplace(scene->robot());
    } catch (...) {
      setup_error = "workspace: " + current_exception_reason();
    }
    for (int i = next++; i < num_trials; i = next++) {
      BenchTrial& out = results[static_cast<std::size_t>(i)];
      try {
        if (!setup_error.empty()) throw std::runtime_error(setup_error);
        out.trial = run_trial(*workspace, sampler, *sampler_workspace,
                              candidate_seed(scene->options().seed, static_cast<std::uint64_t>(i)));
      } catch (...) {
        out.error = current_exception_reason();
        out.trial.feasible = false;
      }
#ifdef FROGGER_WITH_SIM
      if (simulation != nullptr && out.error.empty() && out.trial.feasible) {
        try {
          simulate_trial(*simulation, scene->X_WO(), compile_mutex, out);
        } catch (...) {
          out.pick = {};
          out.pick.requested = true;
          out.pick.error = current_exception_reason();
          out.simulation = nullptr;
        }
      }
#else
      (void)simulation;
      (void)compile_mutex;
#endif
      try {
        done(static_cast<std::size_t>(i), out);
      } catch (...) {
        std::cerr << "frogger-bench: cannot report trial " << i << ": " << current_exception_reason() << "\n";
      }
    }
  };
  const int thread_count = std::max(1, std::min(num_threads, num_trials));
  std::vector<std::thread> threads;
  try {
    for (int t = 1; t < thread_count; ++t) threads.emplace_back(worker);
  } catch (const std::system_error& e) {  // fewer threads than asked: the others still finish the work
    std::cerr << "frogger-bench: started " << threads.size() + 1 << " of " << thread_count << " threads: " << e.what()
              << "\n";
  }
  worker();
  for (std::thread& thread : threads) thread.join();
  return results;
}

#ifdef FROGGER_WITH_RENDER
void render_best(const RobotModelPtr& robot, const bench::BenchObject& object, const ObjectCollisionGeometry& geometry,
                 const Eigen::Isometry3d& X_WO, const std::vector<BenchTrial>& trials, const std::string& method,
                 const std::string& directory) {
  const TrialResult* best = nullptr;
  for (const BenchTrial& bench_trial : trials) {
    const TrialResult& trial = bench_trial.trial;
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
  // The QP plans with the refinement's μ; the simulator's surfaces keep the paper's scene μ.
  sim_options.controller_friction_coefficient = o.friction_coefficient;
  sim_options.pickup_controller = parse_pickup_controller(o.pickup_controller, "--pickup-controller");
  sim_options.squeeze_time_s = o.squeeze_time_s;
  sim_options.object_table_contact = o.object_table_contact;
  sim_options.controller_retract_initial_overlap = o.retract_initial_overlap;
  for (const std::string& setting : o.sim_settings) cli::apply_sim_option(sim_options, setting);
  validate_sim_options(sim_options);
#endif
  RefineOptions base_options;
  base_options.friction_coefficient = o.friction_coefficient;
  base_options.min_normalized_min_weight = o.min_normalized_min_weight;
  base_options.hessian_method = hessian;
  base_options.trial_time_limit_s = o.time_limit_s;
  base_options.max_solves_per_trial = o.max_solves;
  base_options.edge_margin = o.edge_margin;
  base_options.fingertip_penetration = o.fingertip_penetration;
  base_options.ftol_rel = o.ftol_rel;
  base_options.torque_reference = parse_torque_reference(o.torque_reference, "--torque-reference");
  // The same seed for every (object, method): both methods start from the same guesses.
  base_options.seed = o.seed;
  validate_refine_options(base_options);  // bad values are bad input (exit 2), not per-object failures
  const std::string jsonl_path = !o.jsonl_path.empty() ? o.jsonl_path : (o.json_path.empty() ? "" : o.json_path + "l");
  ResultLog log(jsonl_path);

  std::cerr << "frogger-bench: robot " << robot->name() << ", " << objects.size() << " object(s), "
            << o.trials << " trial(s) each, methods " << o.methods << ", seed " << o.seed << ", mu "
            << o.friction_coefficient << ", l_bar " << o.min_normalized_min_weight << ", time limit "
            << o.time_limit_s << " s, edge margin " << o.edge_margin << " m, torques about "
            << o.torque_reference << ", ftol_rel " << o.ftol_rel << ", " << o.threads << " thread(s)\n";
  if (!jsonl_path.empty()) std::cerr << "frogger-bench: streaming results to " << jsonl_path << "\n";
  std::vector<bench::BenchRecord> records;
  std::vector<std::string> object_names;
  std::vector<std::string> object_sources;
  std::vector<nlohmann::json> trial_records;
  nlohmann::json scene_setup_s = nlohmann::json::object();  // [method][object]: scene + sampler set-up (s)
  const auto start = std::chrono::steady_clock::now();
  for (const bench::BenchObject& object : objects) {
    if (!object.model) {
      log.failure(failure_json(object.name, "", std::nullopt, "load", object.load_error));
      continue;
    }
    object_names.push_back(object.name);
    object_sources.push_back(object.source);
    if (object.model->mesh_field() != nullptr) {
      // Which sign path the SDF takes decides much of its cost: say it.
      const MeshReport& report = object.model->report();
      std::cerr << "  " << object.name << ": mesh, " << report.triangle_count << " triangles, "
                << (report.watertight ? "watertight (pseudonormal sign)"
                                      : std::to_string(report.boundary_edges) +
                                            " boundary edges (winding-number sign)");
      if (const SignGrid* grid = object.model->mesh_field()->sign_grid()) {
        std::cerr << "; sign grid " << grid->cells().x() << "x" << grid->cells().y() << "x" << grid->cells().z()
                  << " cells of " << 1e3 * grid->cell_size() << " mm, " << 100.0 * grid->decided_fraction()
                  << " % decided, " << grid->memory_bytes() / 1024 << " KiB, built in "
                  << 1e3 * grid->build_seconds() << " ms";
      }
      std::cerr << "\n";
    }
#ifdef FROGGER_WITH_SIM
    const bool need_geometry = o.simulate || !o.render_dir.empty();
    std::optional<ObjectCollisionGeometry> geometry;
    if (need_geometry) {
      try {
        geometry = cli::sim_object_geometry(object.source, *object.model, o.scale);
        for (const std::string& warning : geometry->warnings) std::cerr << "  " << object.name << ": " << warning << "\n";
      } catch (...) {
        // Refinement still runs; its converged grasps are recorded as simulation errors.
        log.failure(failure_json(object.name, "", std::nullopt, "collision_geometry", current_exception_reason()));
      }
    }
#endif
    for (const std::string& method : methods) {
      RefineOptions options = base_options;
      options.method = parse_method(method);
      std::optional<cli::GraspSetting> setting;
      const auto setup_start = std::chrono::steady_clock::now();
      try {
        setting = cli::make_grasp_setting(robot, object.model, options);
        // Scene (collision pairs, FCL geometry, pyramid) and sampler: once per (object, method).
        scene_setup_s[method][object.name] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
      } catch (...) {
        log.failure(failure_json(object.name, method, std::nullopt, "scene", current_exception_reason()));
        continue;
      }
      std::optional<SimulationContext> simulation;
#ifdef FROGGER_WITH_SIM
      std::string geometry_error;
      if (o.simulate && geometry) simulation = SimulationContext{robot, &object, &*geometry, &sim_options};
      if (o.simulate && !geometry) geometry_error = "no collision geometry for the simulation (see its failure)";
#endif
      const auto record_of = [&](std::size_t i, const BenchTrial& t) {
        nlohmann::json record = cli::trial_json(*robot, t.trial);
        record["object"] = object.name;
        record["method"] = method;
        record["trial"] = i;
        record["converged"] = t.trial.feasible;
        if (!t.error.empty()) record["error"] = t.error;
        if (!t.simulation.is_null()) record["simulation"] = t.simulation;
        if (!t.pick.error.empty()) record["simulation_error"] = t.pick.error;
        if (t.trial.feasible) {
          // Diagnostic: each contact's edge-margin value at r = 4 mm (> 0: within 4 mm of a
          // convex edge, rim or tip, or on a part thinner than 8 mm).
          const GraspEvaluation& e = t.trial.result.evaluation;
          nlohmann::json margins = nlohmann::json::array();
          SdfQueryOptions sdf_options;
          sdf_options.hessian = HessianMethod::kNone;
          SdfResult sdf;
          for (Eigen::Index c = 0; c < e.contact_points_O.cols(); ++c) {
            object.model->query(e.contact_points_O.col(c), sdf_options, sdf);
            margins.push_back(edge_margin_value(*object.model, e.contact_points_O.col(c), edge_ball_normal(sdf), 0.004));
          }
          record["edge_margin_4mm"] = margins;
        }
        return record;
      };
      std::vector<BenchTrial> trials =
          run_trials(setting->scene, *setting->sampler, o.trials, o.threads, simulation ? &*simulation : nullptr,
                     [&](std::size_t i, const BenchTrial& t) {
                       if (!t.error.empty()) log.failure(failure_json(object.name, method, i, "refine", t.error));
                       if (!t.pick.error.empty()) {
                         log.failure(failure_json(object.name, method, i, "simulate", t.pick.error));
                       }
                       log.trial(record_of(i, t));
                     });
#ifdef FROGGER_WITH_SIM
      if (!geometry_error.empty()) {
        for (BenchTrial& t : trials) {
          if (t.trial.feasible && t.error.empty()) t.pick.error = geometry_error;
        }
      }
#endif
#ifdef FROGGER_WITH_RENDER
      if (!o.render_dir.empty() && geometry) {
        try {
          render_best(robot, object, *geometry, setting->scene->X_WO(), trials, method, o.render_dir);
        } catch (...) {
          log.failure(failure_json(object.name, method, std::nullopt, "render", current_exception_reason()));
        }
      }
#endif
      int converged = 0, shaky = 0, gravity = 0, errors = 0;
      for (std::size_t i = 0; i < trials.size(); ++i) {
        BenchTrial& t = trials[i];
        t.pick.requested = o.simulate;
        converged += t.trial.feasible ? 1 : 0;
        shaky += t.pick.shaky_pickup ? 1 : 0;
        gravity += t.pick.gravity ? 1 : 0;
        errors += (t.error.empty() ? 0 : 1) + (t.pick.error.empty() ? 0 : 1);
        trial_records.push_back(record_of(i, t));
        records.push_back({object.name, method, std::move(t.trial), std::move(t.pick), std::move(t.error)});
      }
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "  " << object.name << " / " << method << ": " << converged << "/" << trials.size() << " converged";
      if (o.simulate) std::cerr << ", pick shaky " << shaky << ", 6-gravity " << gravity;
      if (errors > 0) std::cerr << ", " << errors << " error(s)";
      std::cerr << " (" << elapsed << " s elapsed)\n";
    }
  }

  const std::vector<bench::Table1Row> rows = bench::table1_rows(records, methods, object_names);
  std::cout << "robot " << robot->name() << ", objects " << o.objects << ", " << o.trials
            << " trials per object, seed " << o.seed << ", mu " << o.friction_coefficient << ", l_bar "
            << o.min_normalized_min_weight << ", time limit " << o.time_limit_s << " s, edge margin "
            << o.edge_margin << " m, torques about " << o.torque_reference << ", " << o.threads << " thread(s)\n";
  bench::print_table1(rows, std::cout);
  std::cout << "\n";
  bench::print_time_split(rows, std::cout);
  if (!log.failures().empty()) {
    std::cout << log.failures().size() << " failure(s) recorded (the run went on):\n";
    for (const nlohmann::json& f : log.failures()) {
      std::cout << "  " << f["object"].get<std::string>();
      if (f.contains("method")) std::cout << " / " << f["method"].get<std::string>();
      if (f.contains("trial")) std::cout << " trial " << f["trial"].get<std::size_t>();
      std::cout << " (" << f["stage"].get<std::string>() << "): " << f["reason"].get<std::string>() << "\n";
    }
  }

  nlohmann::json summary = nlohmann::json::object(), per_object = nlohmann::json::object();
  for (const bench::Table1Row& row : rows) {
    if (row.object == "overall") {
      summary[row.method] = bench::row_json(row);
    } else {
      per_object[row.method][row.object] = bench::row_json(row);
      if (scene_setup_s.contains(row.method) && scene_setup_s[row.method].contains(row.object)) {
        per_object[row.method][row.object]["scene_setup_s"] = scene_setup_s[row.method][row.object];
      }
    }
  }
  log.summary({{"summary", summary}, {"per_object", per_object}, {"failures", log.failures()}});
  if (!o.json_path.empty()) {
    nlohmann::json document;
    document["robot"] = robot->name();
    document["objects"] = object_names;
    document["object_sources"] = object_sources;
    document["methods"] = methods;
    document["coordinate_names"] = robot->coordinate_names();
    document["options"] = {{"trials", o.trials},
                           {"seed", o.seed},
                           {"time_limit_s", o.time_limit_s},
                           {"max_solves_per_trial", o.max_solves},
                           {"threads", o.threads},
                           {"friction_coefficient", o.friction_coefficient},
                           {"min_normalized_min_weight", o.min_normalized_min_weight},
                           {"scale", o.scale},
                           {"table", !robot->has_floating_base()},
                           {"edge_margin", o.edge_margin},
                           {"ftol_rel", o.ftol_rel},
                           {"torque_reference", o.torque_reference},
                           {"hessian", o.hessian}};
#ifdef FROGGER_WITH_SIM
    if (o.simulate) document["options"]["simulation"] = cli::sim_options_json(sim_options);
#endif
    document["definitions"] = bench::table1_definitions(o.simulate);
    document["summary"] = summary;
    document["per_object"] = per_object;
    document["failures"] = log.failures();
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
  app.add_option("--mu", options.friction_coefficient,
                 "Friction coefficient of the grasp model and the simulation (the paper's Table I: 0.5)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--l-bar", options.min_normalized_min_weight,
                 "FRoGGeR's required m*l* (l_bar in (0, 1]; the paper's Table I: 0.3)")
      ->check(CLI::Range(1e-9, 1.0))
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
  app.add_option("--ftol-rel", options.ftol_rel,
                 "Stop a solve once its point is feasible and -l* changes by less than this relative amount per "
                 "SLSQP iteration (0: off)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--torque-reference", options.torque_reference,
                 "Point the wrenches' torques are taken about: com (centre of mass) or origin (the object frame's "
                 "origin, the paper's)")
      ->check(CLI::IsMember({"com", "origin"}))
      ->capture_default_str();
  app.add_option("--json", options.json_path, "Write every trial, the failures and the summary to this JSON file");
  app.add_option("--jsonl", options.jsonl_path,
                 "Stream one JSON line per trial and failure, then the summary, as they come (default: the --json "
                 "path + 'l')");
  app.add_flag("--simulate", options.simulate,
               "Pick success: MuJoCo shaky pickup and six-gravity test of every converged grasp");
  app.add_option("--sim-seed", options.sim_seed, "Seed of the simulated shake phases")->capture_default_str();
  app.add_option("--pickup-controller", options.pickup_controller,
                 "How the simulated hand holds the object: grasp_controller (the paper's) or servo_squeeze")
      ->capture_default_str();
  app.add_option_function<double>(
         "--fingertip-penetration", [&options](double d_pen) { options.fingertip_penetration = d_pen; },
         "d_pen: how deep (m) a fingertip's own geometry may sink into the object (default: the "
         "robot's, from its hand spec)")
      ->check(CLI::Range(0.0, 0.01));
#ifdef FROGGER_WITH_SIM
  app.add_option("--squeeze-time", options.squeeze_time_s,
                 "Closing: the grasp controller's force ramp / the servo squeeze lasts this long (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--object-table-contact", options.object_table_contact,
               "The object collides with the table in the simulation (off: as the paper's scene)");
  app.add_option("--sim-option", options.sim_settings,
                 "NAME=VALUE: set a numeric or boolean SimOptions field (repeatable), e.g. "
                 "controller_min_normal_force_n=2");
  app.add_option("--retract-initial-overlap", options.retract_initial_overlap,
                 "Grasp controller: fingertips overlapping the object at q* start backed off to touching (true/false)")
      ->capture_default_str();
#endif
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
