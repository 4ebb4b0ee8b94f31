#include "refine_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "grasp_setting.hpp"
#include "object_spec.hpp"
#include "percentiles.hpp"
#include "refine/trial_loop.hpp"
#ifdef FROGGER_REMOTE_MODE
#include "remote_refine_command.hpp"
#endif
#include "robot_spec.hpp"
#include "trial_json.hpp"
#include "worst_violation.hpp"

namespace frogger::cli {
namespace {

struct RefineCommandOptions {
  std::string robot;
  std::string urdf;
  std::string hand;
  std::string object;
  CloudSpec cloud;
  int num_trials = 10;
  std::uint64_t seed = 0;
  std::string json_path;
  std::string method = "frogger";
  int threads = 1;
  double friction_coefficient = RefineOptions{}.friction_coefficient;
  double trial_time_limit_s = RefineOptions{}.trial_time_limit_s;
  int max_solves_per_trial = 0;
  double scale = 1.0;
  int max_evaluations = 0;  // 0: the default (RefineOptions::max_evaluations)
  double edge_margin = 0.0;  // RefineOptions::edge_margin (m), 0: off
  std::string torque_reference = to_string(RefineOptions{}.torque_reference);  // com | origin
#ifdef FROGGER_REMOTE_MODE
  RemoteConnection connection;  // server empty: in-process
  std::string candidates_path;  // remote refine: candidates from a file
  bool generate = false;        // remote mode: the Generate RPC instead of a Refine batch
#endif
};

double mean(const std::vector<double>& values) {
  if (values.empty()) return std::nan("");
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

std::string fixed(double value, int precision) {
  if (std::isnan(value)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value;
  return out.str();
}

std::string scientific(double value) {
  if (std::isnan(value)) return "-";
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << value;
  return out.str();
}

void print_trial_table(const std::vector<TrialResult>& trials, const RefineTolerances& tolerances,
                       std::ostream& out) {
  out << std::right << std::setw(5) << "trial" << std::setw(10) << "feasible" << std::setw(8)
      << "solves" << std::setw(11) << "total s" << std::setw(13) << "s per solve" << std::setw(8)
      << "m*l*" << std::setw(10) << "eps" << "  worst violation (value, x tolerance)\n";
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const TrialResult& trial = trials[i];
    const GraspEvaluation& e = trial.result.evaluation;
    const WorstViolation worst = worst_violation(e.violations, tolerances);
    out << std::setw(5) << i << std::setw(10) << (trial.feasible ? "yes" : "no") << std::setw(8)
        << trial.num_solves << std::setw(11) << fixed(trial.total_time_s, 4) << std::setw(13)
        << fixed(mean(trial.solve_times_s), 4) << std::setw(8) << fixed(e.normalized_min_weight, 3)
        << std::setw(10) << scientific(e.epsilon) << "  " << worst.group;
    if (worst.group != "none") out << " " << scientific(worst.value) << " (" << fixed(worst.ratio, 2) << ")";
    out << "\n";
  }
}

std::vector<double> collect(const std::vector<TrialResult>& trials, bool feasible_only,
                            double (*field)(const TrialResult&)) {
  std::vector<double> values;
  for (const TrialResult& trial : trials) {
    if (!feasible_only || trial.feasible) values.push_back(field(trial));
  }
  return values;
}

nlohmann::json summary_json(const std::vector<TrialResult>& trials) {
  std::vector<double> solve_times, iterations, evaluations, constraint_evaluations;
  // Means per solve (ms) of each part, so the split adds up.
  double sample = 0, setup = 0, kinematics = 0, sdf = 0, metric = 0, collision = 0, callbacks = 0, nlopt = 0,
         slsqp = 0, check = 0;
  for (const TrialResult& trial : trials) {
    solve_times.insert(solve_times.end(), trial.solve_times_s.begin(), trial.solve_times_s.end());
    for (const SolveRecord& r : trial.solves) {
      iterations.push_back(r.iterations);
      evaluations.push_back(r.evaluations);
      constraint_evaluations.push_back(r.constraint_evaluations);
      sample += r.sample_time_s;
      setup += r.timings.setup_s;
      kinematics += r.timings.kinematics_s;
      sdf += r.timings.sdf_s;
      metric += r.timings.metric_s;
      collision += r.timings.collision_s;
      callbacks += r.timings.callbacks_s;
      nlopt += r.timings.nlopt_s;
      slsqp += r.solve_time_s;
      check += r.validation_time_s;
    }
  }
  const double per_solve_ms = iterations.empty() ? 0.0 : 1e3 / static_cast<double>(iterations.size());
  const auto feasible = std::count_if(trials.begin(), trials.end(), [](const TrialResult& t) { return t.feasible; });
  return {
      {"trials", trials.size()},
      {"feasible", feasible},
      {"num_solves", quartiles_json(quartiles(collect(trials, false, [](const TrialResult& t) {
         return static_cast<double>(t.num_solves);
       })))},
      {"total_time_s",
       quartiles_json(quartiles(collect(trials, false, [](const TrialResult& t) { return t.total_time_s; })))},
      {"time_per_solve_s", quartiles_json(quartiles(solve_times))},
      {"iterations", quartiles_json(quartiles(iterations))},
      {"evaluations", quartiles_json(quartiles(evaluations))},
      {"constraint_evaluations", quartiles_json(quartiles(constraint_evaluations))},
      {"mean_time_per_solve_ms",
       {{"sample", sample * per_solve_ms},
        {"setup", setup * per_solve_ms},
        {"kinematics", kinematics * per_solve_ms},
        {"sdf", sdf * per_solve_ms},
        {"metric", metric * per_solve_ms},
        {"collision", collision * per_solve_ms},
        {"callbacks", callbacks * per_solve_ms},
        {"nlopt", nlopt * per_solve_ms},
        {"slsqp", slsqp * per_solve_ms},
        {"check", check * per_solve_ms}}},
      {"l_norm", quartiles_json(quartiles(collect(trials, true, [](const TrialResult& t) {
         return t.result.evaluation.normalized_min_weight;
       })))},
      {"eps", quartiles_json(quartiles(collect(trials, true, [](const TrialResult& t) {
         return t.result.evaluation.epsilon;
       })))},
      {"statistics", "median and quartiles by linear interpolation (NumPy default); time_per_solve_s, "
                     "iterations (SLSQP, objective evaluations with a gradient), evaluations and "
                     "constraint_evaluations over every solve of every trial (time: SLSQP + check, without "
                     "sampling); mean_time_per_solve_ms: means over every solve, kinematics + sdf + metric + "
                     "collision <= callbacks, callbacks + nlopt = slsqp; l_norm and eps over feasible trials only"},
  };
}

void print_summary_line(const nlohmann::json& summary, std::ostream& out) {
  const auto median = [&](const char* key) {
    const nlohmann::json& value = summary[key]["median"];
    return value.is_null() ? std::nan("") : value.get<double>();
  };
  const auto trials = summary["trials"].get<std::size_t>();
  const auto feasible = summary["feasible"].get<std::size_t>();
  const double percent = trials > 0 ? 100.0 * static_cast<double>(feasible) / static_cast<double>(trials) : 0.0;
  out << "summary: feasible " << feasible << "/" << trials << " (" << fixed(percent, 1) << "%), median solves "
      << fixed(median("num_solves"), 1) << ", median total " << fixed(median("total_time_s"), 4)
      << " s, median time per solve " << fixed(median("time_per_solve_s"), 4)
      << " s; over feasible trials: median m*l* " << fixed(median("l_norm"), 3) << ", median eps "
      << scientific(median("eps")) << "\n";
  const nlohmann::json& t = summary["mean_time_per_solve_ms"];
  const auto ms = [&](const char* key) { return fixed(t[key].get<double>(), 3); };
  out << "per solve: median iterations " << fixed(median("iterations"), 0) << ", objective evaluations "
      << fixed(median("evaluations"), 0) << ", constraint evaluations " << fixed(median("constraint_evaluations"), 0)
      << "; mean ms: sample " << ms("sample") << ", setup " << ms("setup") << ", slsqp " << ms("slsqp")
      << " (kinematics " << ms("kinematics") << ", sdf " << ms("sdf") << ", lp " << ms("metric") << ", collision "
      << ms("collision") << ", nlopt " << ms("nlopt") << "), check " << ms("check") << "\n";
}

RefineMethod parse_method(const std::string& name) {
  if (name == "frogger") return RefineMethod::kFrogger;
  if (name == "wu") return RefineMethod::kWu;
  throw InputError("--method: '" + name + "' is not a method (valid: frogger, wu)");
}

#ifdef FROGGER_REMOTE_MODE
int run_remote(const RefineCommandOptions& o) {
  RemoteRefineOptions remote;
  remote.connection = o.connection;
  remote.mode = o.generate ? RemoteMode::kGenerate : RemoteMode::kRefine;
  remote.robot = o.robot.empty() ? remote.robot : o.robot;
  remote.urdf = o.urdf;
  remote.hand = o.hand;
  remote.object = o.object;
  remote.cloud = o.cloud;
  remote.scale = o.scale;
  remote.num_candidates = o.num_trials;
  remote.seed = o.seed;
  remote.method = o.method;
  remote.friction_coefficient = o.friction_coefficient;
  remote.time_limit_s = o.generate ? o.trial_time_limit_s : 0.0;
  remote.max_evaluations = o.max_evaluations;
  remote.max_solves_per_trial = o.max_solves_per_trial;
  remote.edge_margin = o.edge_margin;
  remote.torques_about_origin = o.torque_reference == "origin";  // CLI11 checked: com or origin
  remote.json_path = o.json_path;
  remote.candidates_path = o.candidates_path;
  return run_remote_refine(remote);
}
#endif

int run_refine(const RefineCommandOptions& o) {
#ifdef FROGGER_REMOTE_MODE
  if (!o.connection.server.empty()) {
    return run_remote(o);
  }
#endif
  try {
#ifdef FROGGER_REMOTE_MODE
    require(o.candidates_path.empty(), "--candidates: only with --server (in-process refine samples its own)");
#endif
    require(!o.robot.empty() || !o.urdf.empty(), "--robot: give a builtin robot name, a hand spec path, or --urdf with --hand");
    const RobotModelPtr robot = o.urdf.empty() ? load_robot_spec(o.robot, "--robot") : load_robot_files(o.urdf, o.hand);
    require(o.object.empty() != o.cloud.path.empty(), "--object, --cloud: give exactly one");
    const auto object =
        o.cloud.path.empty() ? load_object_spec(o.object, o.scale, "--object") : load_cloud_spec(o.cloud, o.scale);
    std::cout << describe_reconstruction(*object);

    RefineOptions options;
    options.method = parse_method(o.method);
    options.friction_coefficient = o.friction_coefficient;
    options.trial_time_limit_s = o.trial_time_limit_s;
    options.max_solves_per_trial = o.max_solves_per_trial;
    if (o.max_evaluations > 0) options.max_evaluations = o.max_evaluations;
    options.edge_margin = o.edge_margin;
    options.torque_reference = parse_torque_reference(o.torque_reference, "--torque-reference");
    options.seed = o.seed;
    const GraspSetting setting = make_grasp_setting(robot, object, options);

    std::cout << "frogger refine: robot " << robot->name() << " (" << to_string(robot->base_type())
              << " base), object " << object->name() << (setting.on_table ? " on the table" : " at the origin")
              << ", method " << o.method << ", " << o.num_trials << " trial(s), seed " << o.seed << ", "
              << o.threads << " thread(s)\n";
    const std::vector<TrialResult> trials = generate_trials(setting.scene, *setting.sampler, o.num_trials, o.threads);
    const RefineOptions& used = setting.scene->options();
    print_trial_table(trials, used.tolerances, std::cout);
    const nlohmann::json summary = summary_json(trials);
    print_summary_line(summary, std::cout);

    if (!o.json_path.empty()) {
      nlohmann::json document;
      document["robot"] = robot->name();
      document["object"] = object->name();
      document["object_spec"] = o.object;
      document["method"] = o.method;
      document["coordinate_names"] = robot->coordinate_names();
      nlohmann::json tips = nlohmann::json::array();
      for (const Fingertip& tip : robot->fingertips()) tips.push_back(tip.name);
      document["fingertips"] = std::move(tips);
      const Eigen::Isometry3d& X_WO = setting.scene->X_WO();
      const Eigen::Quaterniond q_WO(X_WO.rotation());
      document["X_WO"] = {{"p_WO", vector_json(X_WO.translation())},
                          {"q_WO_wxyz", {q_WO.w(), q_WO.x(), q_WO.y(), q_WO.z()}}};
      document["options"] = {{"seed", o.seed},
                             {"threads", o.threads},
                             {"friction_coefficient", used.friction_coefficient},
                             {"pyramid_sides", used.pyramid_sides},
                             {"min_normalized_min_weight", used.min_normalized_min_weight},
                             {"trial_time_limit_s", used.trial_time_limit_s},
                             {"max_solves_per_trial", used.max_solves_per_trial},
                             {"table", used.table},
                             {"edge_margin", used.edge_margin},
                             {"torque_reference", to_string(used.torque_reference)},
                             {"scale", o.scale}};
      nlohmann::json records = nlohmann::json::array();
      for (std::size_t i = 0; i < trials.size(); ++i) {
        nlohmann::json record = trial_json(*robot, trials[i]);
        record["trial"] = i;
        records.push_back(std::move(record));
      }
      document["trials"] = std::move(records);
      document["summary"] = summary;
      write_json_file(document, o.json_path, "--json");
      std::cout << "wrote " << o.json_path << "\n";
    }
    return 0;
  } catch (const InputError& e) {
    std::cerr << "frogger refine: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

namespace {

void add_trial_command(CLI::App& app, int& exit_status, bool generate) {
  auto options = std::make_shared<RefineCommandOptions>();
  CLI::App* command =
      generate ? app.add_subcommand("generate",
                                    "n trials of the sample -> refine loop in-process; with --server, the "
                                    "server's Generate RPC streams n feasible grasps")
               : app.add_subcommand("refine",
                                    "n trials of the sample -> refine loop in-process; with --server, n "
                                    "candidates sampled here are refined as one batch on the server");
#ifdef FROGGER_REMOTE_MODE
  options->generate = generate;
  add_remote_options(*command, options->connection, /*server_optional=*/true);
  if (!generate) {
    command->add_option("--candidates", options->candidates_path,
                        "With --server: refine the candidates of this JSON file ({\"candidates\": [[q...]]}, "
                        "canonical q), .npy array (N, nq) of numpy.save, or .npz of numpy.savez with the array "
                        "'candidates' (or a single array) instead of sampled ones")
        ->check(CLI::ExistingFile);
  }
#endif
  CLI::Option* robot = command->add_option(
      "--robot", options->robot, "Builtin robot (allegro_rh, fr3_allegro_rh, barrett_bh280) or a .hand.json path");
  CLI::Option* urdf = command->add_option("--urdf", options->urdf, "A URDF file (with --hand)")->check(CLI::ExistingFile);
  CLI::Option* hand = command->add_option("--hand", options->hand, "Its hand spec (.hand.json)")->check(CLI::ExistingFile);
  urdf->needs(hand);
  hand->needs(urdf);
  urdf->excludes(robot);
  CLI::Option* object = command->add_option(
      "--object", options->object,
      "Mesh file, builtin object name, or primitive spec: sphere:R, box:X,Y,Z, cylinder:R,L, "
      "capsule:R,L, ellipsoid:A,B,C (m)");
  CLI::Option* cloud =
      command
          ->add_option("--cloud", options->cloud.path,
                       "A point cloud (.ply or .xyz, metres times --scale) reconstructed into the object; "
                       "the unseen side is closed by the reconstruction")
          ->check(CLI::ExistingFile);
  object->excludes(cloud);
  cloud->excludes(object);
  command
      ->add_option("--viewpoint", options->cloud.viewpoints,
                   "Camera position X,Y,Z (m) that saw the cloud; repeat for several (normals face it)")
      ->needs(cloud);
  command->add_option("--grid-resolution", options->cloud.grid_resolution,
                      "Reconstruction grid cells along the cloud's longest side (16 to 256; default 64)")
      ->check(CLI::Range(16, 256))
      ->needs(cloud);
  command->add_option("--n", options->num_trials, "Number of trials")->check(CLI::Range(1, 1000000))->capture_default_str();
  command->add_option("--seed", options->seed, "Seed of the request (trial i uses candidate_seed(seed, i))")
      ->capture_default_str();
  command->add_option("--json", options->json_path, "Write the full results to this JSON file");
  command->add_option("--method", options->method, "frogger or wu (Wu et al. baseline)")
      ->check(CLI::IsMember({"frogger", "wu"}))
      ->capture_default_str();
  command->add_option("--threads", options->threads, "Worker threads")->check(CLI::Range(1, 1024))->capture_default_str();
  command->add_option("--mu", options->friction_coefficient, "Friction coefficient")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--time-limit", options->trial_time_limit_s, "Wall-clock limit of one trial (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--max-solves", options->max_solves_per_trial, "At most this many solves per trial (0: no limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command->add_option("--max-evaluations", options->max_evaluations, "NLopt maxeval per solve (0: 1000)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  command
      ->add_option("--edge-margin", options->edge_margin,
                   "Keep every contact this far (m) from convex edges and tips: a ball of this radius "
                   "tangent at the contact must fit inside the object (0: off, at most 0.02)")
      ->check(CLI::Range(0.0, 0.02))
      ->capture_default_str();
  command
      ->add_option("--torque-reference", options->torque_reference,
                   "Point the wrenches' torques are taken about: com (the object's centre of mass) or origin "
                   "(the object frame's origin, the paper's)")
      ->check(CLI::IsMember({"com", "origin"}))
      ->capture_default_str();
  command->add_option("--scale", options->scale, "Multiply every object length by this (e.g. 0.001 for mm meshes)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->callback([options, &exit_status] { exit_status = run_refine(*options); });
}

}  // namespace

void add_refine_command(CLI::App& app, int& exit_status) {
  add_trial_command(app, exit_status, /*generate=*/false);
  add_trial_command(app, exit_status, /*generate=*/true);
}

}  // namespace frogger::cli
