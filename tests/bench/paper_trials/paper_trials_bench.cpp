// frogger-paper-trials: the FRoGGeR authors' own Table I grasps through our independent
// validator and (in a MuJoCo build) our shaky pickup, side by side with their Drake pickup.
//
//   frogger-paper-trials --trials-dir ../shared/reference/paper_trials --ycb-dir ../shared/ycb
//                        [--objects 003_cracker_box,011_banana] [--methods frogger,wu]
//                        [--robot fr3_allegro_rh] [--threads 2] [--json out.jsonl]
//                        [--no-simulate] [--gravity-test] [--sim-seed 0]
//                        [--pickup-controller grasp_controller|servo_squeeze] [--our-mass-properties]
//                        [--first-grasps N] [--damp-world-velocity]
//                        [--sim-option NAME=VALUE ...]
//
// For each object: our mesh (<name>_clean.obj when present), the object at their X_WO (lifted
// onto the table when our mesh reaches below it there), their μ, l̄, d_min and d_pen; each of
// their q* is checked by GraspValidator (surface, joint limits, collision, m·l*), and each
// converged one (their pick_success not null) is simulated with simulate_grasp: SimOptions at
// their defaults (the paper's protocol) but for the controller's μ (their μ), the object with
// the mass properties their Drake scene gave it (their mass and inertia, the centre of mass at
// the mesh origin; --our-mass-properties: our mesh's at 150 kg/m³). --json writes one JSON line per grasp as soon as it is done (an interrupted run
// keeps what it finished) and a summary line at the end; a grasp's or an object's failure is
// recorded with its reason and the run goes on.
//
// Exit status 0 when it ran, 2 for bad input.

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "object/object_model.hpp"
#include "object_spec.hpp"
#include "paper_trials.hpp"
#include "refine/grasp_validation.hpp"
#include "robot_spec.hpp"
#include "trial_json.hpp"
#ifdef FROGGER_WITH_SIM
#include "sim/grasp_simulation.hpp"
#include "sim/sim_scene.hpp"
#include "sim_support.hpp"
#endif

namespace {

using namespace frogger;
using nlohmann::json;

struct Options {
  std::string trials_dir = std::string(FROGGER_SHARED_DIR) + "/reference/paper_trials";
  std::string ycb_dir = std::string(FROGGER_SHARED_DIR) + "/ycb";
  std::string objects;  // empty: every <name>.json in trials_dir
  std::string methods = "frogger,wu";
  std::string robot = "fr3_allegro_rh";
  int threads = 1;
  std::string json_path;
  bool simulate = true;
  bool gravity_test = false;
  std::uint64_t sim_seed = 0;
  std::string pickup_controller = "grasp_controller";
  bool our_mass_properties = false;
  int first_grasps = 0;  // > 0: only each method's first N trials
  bool damp_world_velocity = false;
  std::vector<std::string> sim_options;  // NAME=VALUE, applied last (README "Calibration")
};


std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ',')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

// One JSON line at a time, flushed, from any thread.
class JsonLines {
 public:
  explicit JsonLines(const std::string& path) {
    if (path.empty()) return;
    stream_.open(path, std::ios::out | std::ios::trunc);
    require(stream_.good(), "--json: cannot write " + path);
  }
  void write(const json& record) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!stream_.is_open()) return;
    stream_ << record.dump() << "\n";
    stream_.flush();
  }

 private:
  std::mutex mutex_;
  std::ofstream stream_;
};

// What one of their grasps gave in our hands.
struct GraspOutcome {
  bool converged = false;        // theirs
  bool their_held = false;       // theirs, when converged
  bool checked = false;          // our validator ran
  bool feasible = false;
  bool surface_ok = false, joints_ok = false, collision_ok = false, min_weight_ok = false;
  double max_abs_surface = 0.0;  // max_i |s(p_i)| (m)
  double normalized_min_weight = 0.0;
  double their_normalized_l = 0.0;
  bool simulated = false;
  bool our_held = false;
};

// Per object and method.
struct Tally {
  std::string object, method;
  std::string error;  // the object's failure, when it failed as a whole
  std::vector<GraspOutcome> grasps;
};

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string percent(int numerator, int denominator) {
  if (denominator == 0) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 100.0 * numerator / denominator << "%";
  return out.str();
}

// Runs every grasp of one object (both methods) on `threads` workers.
void run_object(const Options& o, const RobotModelPtr& robot, const std::string& name,
                const std::vector<std::string>& methods, JsonLines& out, std::vector<Tally>& tallies) {
  const std::string trials_path = (std::filesystem::path(o.trials_dir) / (name + ".json")).string();
  const std::size_t first_tally = tallies.size();
  try {
    const paper::PaperTrials trials = paper::read_paper_trials(trials_path, robot->nq());
    const std::string mesh_path = paper::object_mesh_path(o.ycb_dir, name);
    require(!mesh_path.empty(), "--ycb-dir: no " + name + "/" + name + "[_clean].obj in " + o.ycb_dir);
    const std::shared_ptr<const ObjectModel> object = cli::load_object_spec(mesh_path, 1.0, "--ycb-dir", 150.0);

    struct MethodRun {
      const paper::PaperMethod* method = nullptr;
      RefineScenePtr scene;
      double lift_m = 0.0;
      size_t tally = 0;
    };
    std::vector<MethodRun> runs;
    for (const paper::PaperMethod& m : trials.methods) {
      if (std::find(methods.begin(), methods.end(), m.method) == methods.end()) continue;
      MethodRun run;
      run.method = &m;
      run.scene = paper::paper_scene(robot, object, m, run.lift_m);
      run.tally = tallies.size();
      tallies.push_back({name, m.method, "", std::vector<GraspOutcome>(m.grasps.size())});
      runs.push_back(run);
      const MassProperties& mp = object->mass_properties();
      out.write({{"object", name},
                 {"method", m.method},
                 {"mesh", mesh_path},
                 {"their_mass_kg", m.mass},
                 {"our_mass_kg", mp.mass},
                 {"our_density", mp.density},
                 {"their_lb_O", {m.lower_O.x(), m.lower_O.y(), m.lower_O.z()}},
                 {"their_ub_O", {m.upper_O.x(), m.upper_O.y(), m.upper_O.z()}},
                 {"our_lb_O",
                  {object->bounding_box().lower.x(), object->bounding_box().lower.y(), object->bounding_box().lower.z()}},
                 {"our_ub_O",
                  {object->bounding_box().upper.x(), object->bounding_box().upper.y(), object->bounding_box().upper.z()}},
                 {"object_lift_m", run.lift_m},
                 {"mu", m.friction_coefficient},
                 {"th_t", m.fingertip_theta},
                 {"simplified", m.simplified}});
    }
#ifdef FROGGER_WITH_SIM
    const ObjectCollisionGeometry geometry = cli::sim_object_geometry(mesh_path, *object, 1.0);
    std::mutex compile_mutex;  // MuJoCo's XML compiler: one scene at a time (as frogger-bench)
#endif
    struct Item {
      size_t run, grasp;
    };
    std::vector<Item> items;
    for (size_t r = 0; r < runs.size(); ++r) {
      for (size_t g = 0; g < runs[r].method->grasps.size(); ++g) {
        if (o.first_grasps > 0 && g >= static_cast<size_t>(o.first_grasps)) break;
        items.push_back({r, g});
      }
    }
    std::atomic<size_t> next{0};
    const auto worker = [&] {
      std::vector<std::unique_ptr<GraspValidator>> validators(runs.size());
      for (size_t i = next++; i < items.size(); i = next++) {
        const MethodRun& run = runs[items[i].run];
        const paper::PaperGrasp& grasp = run.method->grasps[items[i].grasp];
        GraspOutcome& outcome = tallies[run.tally].grasps[items[i].grasp];
        outcome.converged = grasp.converged;
        outcome.their_held = grasp.their_pick_success.value_or(false);
        outcome.their_normalized_l = grasp.their_normalized_l.value_or(std::nan(""));
        json record = {{"object", name},
                       {"method", run.method->method},
                       {"index", grasp.index},
                       {"converged", grasp.converged},
                       {"their_pick_success", grasp.their_pick_success ? json(*grasp.their_pick_success) : json()},
                       {"their_normalized_min_weight",
                        grasp.their_normalized_l ? json(*grasp.their_normalized_l) : json()}};
        if (grasp.q.size() == 0) {  // no grasp: nothing of ours to run
          out.write(record);
          continue;
        }
        try {
          if (!validators[items[i].run]) validators[items[i].run] = std::make_unique<GraspValidator>(run.scene);
          const GraspEvaluation e = validators[items[i].run]->evaluate(grasp.q, Eigen::Matrix3d::Identity());
          const RefineTolerances& tol = run.scene->options().tolerances;
          outcome.checked = true;
          outcome.feasible = e.feasible;
          outcome.surface_ok = e.violations.surface <= tol.surface;
          outcome.joints_ok = e.violations.joint_limits <= tol.joint_limits;
          outcome.collision_ok = e.violations.collision <= tol.collision;
          outcome.min_weight_ok = e.normalized_min_weight >= run.scene->options().min_normalized_min_weight - tol.min_weight;
          outcome.max_abs_surface = e.violations.surface;
          outcome.normalized_min_weight = e.normalized_min_weight;
          record["check"] = cli::evaluation_json(run.scene->robot(), e);
          record["check"]["feasible"] = e.feasible;
          if (e.worst_collision_pair >= 0) {  // which pair, by name: the collision column's cause
            const CollisionPair& pair =
                run.scene->collision_scene()->pairs()[static_cast<size_t>(e.worst_collision_pair)];
            const RobotModel& robot_model = run.scene->robot();
            record["worst_collision"] = {
                {"kind", to_string(pair.kind)},
                {"link_a", robot_model.link(pair.link_a).name},
                {"link_b", pair.link_b >= 0 ? robot_model.link(pair.link_b).name : std::string()},
                {"distance_m", e.collision_distances[e.worst_collision_pair]},
                {"required_m", pair.required_distance}};
          }
#ifdef FROGGER_WITH_SIM
          if (o.simulate && grasp.converged) {
            SimOptions sim;
            sim.pickup_controller = parse_pickup_controller(o.pickup_controller, "--pickup-controller");
            sim.controller_friction_coefficient = run.method->friction_coefficient;
            sim.run_gravity_test = o.gravity_test;
            sim.controller_damp_world_velocity = o.damp_world_velocity;
            sim.seed = o.sim_seed;
            for (const std::string& assignment : o.sim_options) cli::apply_sim_option(sim, assignment);
            std::unique_ptr<SimScene> scene;
            {
              const std::lock_guard<std::mutex> lock(compile_mutex);
              SimSceneSpec spec = cli::grasp_scene_spec(robot, object, geometry, run.scene->X_WO(), grasp.q,
                                                        Eigen::Matrix3d::Identity(), sim);
              if (!o.our_mass_properties) {
                // Their Drake object: their mass and inertia, the centre of mass at the origin.
                spec.object_inertial = ObjectInertial{run.method->mass, Eigen::Vector3d::Zero(), run.method->inertia};
              }
              scene = std::make_unique<SimScene>(spec);
            }
            const GraspSimulationResult r = simulate_grasp(*scene);
            outcome.simulated = true;
            outcome.our_held = r.shaky_pickup.success;
            record["pickup"] = cli::simulation_json(r);
          }
#endif
        } catch (const std::exception& e) {
          record["error"] = e.what();
        }
        out.write(record);
      }
    };
    std::vector<std::thread> workers;
    for (int t = 1; t < o.threads; ++t) workers.emplace_back(worker);
    worker();
    for (std::thread& t : workers) t.join();
  } catch (const std::exception& e) {
    // The object as a whole failed (its file, its mesh, its scene): recorded, the run goes on.
    std::cerr << "frogger-paper-trials: " << name << ": " << e.what() << "\n";
    out.write({{"object", name}, {"error", e.what()}});
    if (tallies.size() == first_tally) {
      tallies.push_back({name, "-", e.what(), {}});
    } else {
      for (size_t t = first_tally; t < tallies.size(); ++t) tallies[t].error = e.what();
    }
  }
}

json print_summary(const std::vector<Tally>& tallies, bool simulated, std::ostream& out) {
  json summary = json::array();
  out << "\nOur validator on their converged grasps (pass counts; tolerances: surface 0.5 mm, joints 0.01, "
         "collision 1 mm, m*l* >= l_cutoff 0.3):\n";
  out << std::left << std::setw(22) << "object" << std::setw(9) << "method" << std::right << std::setw(5) << "n"
      << std::setw(9) << "surface" << std::setw(8) << "joints" << std::setw(10) << "collision" << std::setw(8)
      << "m*l*" << std::setw(9) << "overall" << std::setw(13) << "med |s| mm" << std::setw(13) << "max |s| mm"
      << std::setw(14) << "med d(m*l*)" << "\n";
  std::map<std::string, std::array<int, 6>> method_totals;  // n, surface, joints, collision, m*l*, overall
  for (const Tally& t : tallies) {
    if (!t.error.empty()) {
      out << std::left << std::setw(22) << t.object << std::setw(9) << t.method << "  failed: " << t.error << "\n";
      summary.push_back({{"object", t.object}, {"method", t.method}, {"error", t.error}});
      continue;
    }
    int n = 0, surface = 0, joints = 0, collision = 0, min_weight = 0, overall = 0;
    std::vector<double> abs_s, dl;
    for (const GraspOutcome& g : t.grasps) {
      if (!g.converged || !g.checked) continue;
      ++n;
      surface += g.surface_ok;
      joints += g.joints_ok;
      collision += g.collision_ok;
      min_weight += g.min_weight_ok;
      overall += g.feasible;
      abs_s.push_back(g.max_abs_surface);
      if (std::isfinite(g.their_normalized_l)) dl.push_back(std::abs(g.normalized_min_weight - g.their_normalized_l));
    }
    std::array<int, 6>& total = method_totals[t.method];
    const std::array<int, 6> row{n, surface, joints, collision, min_weight, overall};
    for (size_t k = 0; k < 6; ++k) total[k] += row[k];
    out << std::left << std::setw(22) << t.object << std::setw(9) << t.method << std::right << std::setw(5) << n
        << std::setw(9) << surface << std::setw(8) << joints << std::setw(10) << collision << std::setw(8)
        << min_weight << std::setw(9) << overall << std::fixed << std::setprecision(3) << std::setw(13)
        << 1e3 * median(abs_s) << std::setw(13)
        << (abs_s.empty() ? std::nan("") : 1e3 * *std::max_element(abs_s.begin(), abs_s.end())) << std::setw(14)
        << median(dl) << "\n";
    summary.push_back({{"object", t.object},
                       {"method", t.method},
                       {"converged", n},
                       {"surface_pass", surface},
                       {"joint_limits_pass", joints},
                       {"collision_pass", collision},
                       {"min_weight_pass", min_weight},
                       {"feasible", overall},
                       {"median_max_abs_surface_m", median(abs_s)},
                       {"median_abs_normalized_min_weight_difference", median(dl)}});
  }
  for (const auto& [method, total] : method_totals) {
    out << std::left << std::setw(22) << "all" << std::setw(9) << method << std::right << std::setw(5) << total[0]
        << std::setw(9) << total[1] << std::setw(8) << total[2] << std::setw(10) << total[3] << std::setw(8)
        << total[4] << std::setw(9) << total[5] << "   (surface " << percent(total[1], total[0]) << ", overall "
        << percent(total[5], total[0]) << ")\n";
  }

  // Their pick success, over converged trials (the paper's percentages) and over all trials.
  out << "\nTheir Drake pickup: held / converged (the paper's %) and held / all trials:\n";
  std::map<std::string, std::array<int, 3>> theirs;  // held, converged, all
  for (const Tally& t : tallies) {
    std::array<int, 3>& c = theirs[t.method];
    for (const GraspOutcome& g : t.grasps) {
      c[0] += g.converged && g.their_held;
      c[1] += g.converged;
      c[2] += 1;
    }
  }
  for (const auto& [method, c] : theirs) {
    if (method == "-") continue;
    out << "  " << std::left << std::setw(9) << method << std::right << c[0] << "/" << c[1] << " = "
        << percent(c[0], c[1]) << " over converged, " << c[0] << "/" << c[2] << " = " << percent(c[0], c[2])
        << " over all trials\n";
  }

  json agreement = json::array();
  if (simulated) {
    out << "\nPickup agreement on their converged grasps (ours: simulate_grasp shaky pickup; theirs: Drake):\n";
    out << std::left << std::setw(22) << "object" << std::setw(9) << "method" << std::right << std::setw(5) << "n"
        << std::setw(12) << "both held" << std::setw(14) << "both dropped" << std::setw(11) << "only ours"
        << std::setw(13) << "only theirs" << std::setw(8) << "agree" << std::setw(9) << "agree %" << "\n";
    std::array<int, 5> all{};  // n, both held, both dropped, only ours, only theirs
    const auto row = [&](const std::string& object, const std::string& method, const std::array<int, 5>& c) {
      out << std::left << std::setw(22) << object << std::setw(9) << method << std::right << std::setw(5) << c[0]
          << std::setw(12) << c[1] << std::setw(14) << c[2] << std::setw(11) << c[3] << std::setw(13) << c[4]
          << std::setw(8) << c[1] + c[2] << std::setw(9) << percent(c[1] + c[2], c[0]) << "\n";
    };
    for (const Tally& t : tallies) {
      if (!t.error.empty()) continue;
      std::array<int, 5> c{};
      for (const GraspOutcome& g : t.grasps) {
        if (!g.converged || !g.simulated) continue;
        ++c[0];
        c[1] += g.our_held && g.their_held;
        c[2] += !g.our_held && !g.their_held;
        c[3] += g.our_held && !g.their_held;
        c[4] += !g.our_held && g.their_held;
      }
      for (size_t k = 0; k < 5; ++k) all[k] += c[k];
      row(t.object, t.method, c);
      agreement.push_back({{"object", t.object},
                           {"method", t.method},
                           {"simulated", c[0]},
                           {"both_held", c[1]},
                           {"both_dropped", c[2]},
                           {"only_ours_held", c[3]},
                           {"only_theirs_held", c[4]},
                           {"ours_held", c[1] + c[3]},
                           {"theirs_held", c[1] + c[4]},
                           {"agree", c[1] + c[2]}});
    }
    row("overall", "", all);
  }
  return {{"summary", {{"validator", summary}, {"agreement", agreement}}}};
}

int run(const Options& o) {
  const std::vector<std::string> methods = split(o.methods);
  require(!methods.empty(), "--methods: none given (frogger, wu)");
  for (const std::string& m : methods) require(m == "frogger" || m == "wu", "--methods: unknown method '" + m + "'");
  std::vector<std::string> objects = split(o.objects);
  if (objects.empty()) {
    std::error_code error;
    require(std::filesystem::is_directory(o.trials_dir, error), "--trials-dir: " + o.trials_dir + " is not a directory");
    for (const auto& entry : std::filesystem::directory_iterator(o.trials_dir)) {
      if (entry.path().extension() == ".json") objects.push_back(entry.path().stem().string());
    }
    std::sort(objects.begin(), objects.end());
    require(!objects.empty(), "--trials-dir: no <object>.json in " + o.trials_dir);
  }
  const RobotModelPtr robot = cli::load_robot_spec(o.robot, "--robot");
  bool simulate = o.simulate;
#ifndef FROGGER_WITH_SIM
  if (simulate) std::cout << "frogger-paper-trials: built without MuJoCo: validator only, no pickup\n";
  simulate = false;
#endif
  json sim_record;
#ifdef FROGGER_WITH_SIM
  {
    // Bad --sim-option input stops the run before any grasp (exit 2), and the options are recorded.
    SimOptions sim;
    sim.pickup_controller = parse_pickup_controller(o.pickup_controller, "--pickup-controller");
    for (const std::string& assignment : o.sim_options) cli::apply_sim_option(sim, assignment);
    validate_sim_options(sim);
    sim_record = cli::sim_options_json(sim);  // the controller's μ is each method's own
  }
#else
  require(o.sim_options.empty(), "--sim-option: built without MuJoCo, there is no pickup to set");
#endif
  JsonLines out(o.json_path);
  if (simulate) out.write({{"sim_options", sim_record}, {"sim_option_flags", o.sim_options}});
  std::cout << "frogger-paper-trials: " << objects.size() << " object(s), methods " << o.methods << ", robot "
            << o.robot << ", " << o.threads << " thread(s)" << (simulate ? ", shaky pickup" : ", no pickup")
            << (simulate && o.gravity_test ? " + six-gravity test" : "") << "\n";
  std::vector<Tally> tallies;
  for (const std::string& name : objects) {
    run_object(o, robot, name, methods, out, tallies);
    std::cout << "  " << name << " done\n" << std::flush;
  }
  out.write(print_summary(tallies, simulate, std::cout));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"The FRoGGeR authors' Table I grasps through our validator and shaky pickup"};
  app.add_option("--trials-dir", options.trials_dir, "Directory of <object>.json paper-trials files")
      ->capture_default_str();
  app.add_option("--ycb-dir", options.ycb_dir, "Directory of <object>/<object>[_clean].obj meshes")
      ->capture_default_str();
  app.add_option("--objects", options.objects, "Comma-separated object names (default: every file)");
  app.add_option("--methods", options.methods, "Comma-separated: frogger, wu")->capture_default_str();
  app.add_option("--robot", options.robot, "Robot: builtin name or hand spec path (fixed base, their 23 coordinates)")
      ->capture_default_str();
  app.add_option("--threads", options.threads, "Worker threads")->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--json", options.json_path, "Write one JSON line per grasp, then the summary, to this file");
  bool no_simulate = false;
  app.add_flag("--no-simulate", no_simulate, "Validator only, no pickup");
  app.add_flag("--gravity-test", options.gravity_test, "Also run the six-gravity test (slower)");
  app.add_option("--sim-seed", options.sim_seed, "Seed of the simulated shake phases")->capture_default_str();
  app.add_option("--first-grasps", options.first_grasps, "Only each method's first N trials per object (0: all)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--pickup-controller", options.pickup_controller, "grasp_controller or servo_squeeze")
      ->capture_default_str();
  app.add_flag("--damp-world-velocity", options.damp_world_velocity,
               "The controller damps the object's world velocity, as the paper's code (default: relative to the palm)");
  app.add_option("--sim-option", options.sim_options,
                 "NAME=VALUE: set a SimOptions field for the pickup (repeatable; e.g. paper_start=true, "
                 "timestep_s=0.001, base_trajectory_knots=101)");
  app.add_flag("--our-mass-properties", options.our_mass_properties,
               "Simulate the object with our mesh's mass properties at 150 kg/m^3 (default: theirs, as their "
               "Drake scene had them: their mass and inertia, centre of mass at the mesh origin)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "frogger-paper-trials: error: " << e.what() << "\n";
    return 2;
  }
  options.simulate = !no_simulate;
  try {
    return run(options);
  } catch (const InputError& e) {
    std::cerr << "frogger-paper-trials: error: " << e.what() << "\n";
    return 2;
  }
}
