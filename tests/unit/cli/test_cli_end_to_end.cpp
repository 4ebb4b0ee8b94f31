// End-to-end runs of the real `frogger` and `frogger-bench` executables on builtin objects:
// JSON reports parse and carry their documented fields, and bad input exits with status 2.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using frogger::test::RunResult;

RunResult run(const std::string& command_line) { return frogger::test::run_command(command_line); }

nlohmann::json read_json(const fs::path& path) {
  std::ifstream stream(path);
  return nlohmann::json::parse(stream);
}

fs::path temp_path(const std::string& name) { return fs::path(::testing::TempDir()) / name; }

const std::string kFrogger = FROGGER_CLI_BINARY;

// The tolerances of RefineTolerances' defaults, to check that "feasible" agrees with the
// reported violations.
bool within_default_tolerances(const nlohmann::json& v) {
  return v["joint_limits"].get<double>() <= 1e-2 && v["surface"].get<double>() <= 5e-4 &&
         v["collision"].get<double>() <= 1e-3 && v["min_weight"].get<double>() <= 1e-5 &&
         v["force_closure"].get<double>() <= 1e-5 && v["coupling"].get<double>() <= 1e-6;
}

TEST(CliRefine, TwoTrialsOnASphereWriteAConsistentReport) {
  const fs::path json_path = temp_path("cli_refine_sphere.json");
  fs::remove(json_path);
  const RunResult r = run(kFrogger + " refine --robot allegro_rh --object analytic_sphere --n 2 --seed 0" +
                          " --time-limit 10 --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("summary: feasible"));
  const nlohmann::json doc = read_json(json_path);
  EXPECT_EQ(doc["robot"], "allegro_rh");
  EXPECT_EQ(doc["method"], "frogger");
  const auto names = doc["coordinate_names"];
  ASSERT_EQ(names.size(), 22u);
  EXPECT_EQ(names[0], "base_x");
  ASSERT_EQ(doc["trials"].size(), 2u);
  int feasible = 0;
  for (const nlohmann::json& trial : doc["trials"]) {
    for (const char* key : {"seed", "feasible", "num_solves", "total_time_s", "solve_times_s", "q", "base",
                            "l_norm", "eps", "violations", "contacts", "nlopt_status", "nlopt_status_name"}) {
      EXPECT_TRUE(trial.contains(key)) << key;
    }
    EXPECT_EQ(trial["q"].size(), names.size());
    EXPECT_EQ(trial["solve_times_s"].size(), trial["num_solves"].get<std::size_t>());
    EXPECT_GE(trial["num_solves"].get<int>(), 1);
    EXPECT_EQ(trial["base"]["q_WB_wxyz"].size(), 4u);
    EXPECT_EQ(trial["contacts"].size(), 4u);  // the Allegro's four fingertips
    for (const nlohmann::json& contact : trial["contacts"]) {
      EXPECT_EQ(contact["p_O"].size(), 3u);
      EXPECT_EQ(contact["n_O"].size(), 3u);
    }
    const bool is_feasible = trial["feasible"].get<bool>();
    EXPECT_EQ(is_feasible, within_default_tolerances(trial["violations"])) << trial["violations"].dump();
    if (is_feasible) {
      ++feasible;
      EXPECT_GE(trial["l_norm"].get<double>(), 0.3 - 1e-5);  // FRoGGeR's m*l* >= l_bar
      EXPECT_EQ(trial["first_violated"], "");
    }
  }
  EXPECT_EQ(doc["summary"]["feasible"].get<int>(), feasible);
  EXPECT_EQ(doc["summary"]["trials"].get<int>(), 2);
  fs::remove(json_path);
}

// `frogger evaluate` re-checks saved grasps from scratch: the same verdict and metrics as the
// report it reads, and named errors for a malformed file.
TEST(CliEvaluate, RecheckOfARefineReportAgreesWithIt) {
  const fs::path report = temp_path("cli_evaluate_input.json");
  const fs::path checked = temp_path("cli_evaluate_output.json");
  fs::remove(report);
  fs::remove(checked);
  const RunResult refined = run(kFrogger + " refine --robot allegro_rh --object box --n 2 --seed 3" +
                                " --time-limit 10 --json " + report.string());
  ASSERT_EQ(refined.exit_status, 0) << refined.output;
  const RunResult r = run(kFrogger + " evaluate " + report.string() + " --json " + checked.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("in-process"));
  const nlohmann::json before = read_json(report);
  const nlohmann::json after = read_json(checked);
  ASSERT_EQ(after["evaluations"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& trial = before["trials"][i];
    const nlohmann::json& evaluation = after["evaluations"][i];
    EXPECT_EQ(evaluation["feasible"], trial["feasible"]);
    EXPECT_NEAR(evaluation["l_norm"].get<double>(), trial["l_norm"].get<double>(), 1e-9);
    EXPECT_EQ(evaluation["first_violated"], trial["first_violated"]);
  }

  // A grasp with the wrong number of coordinates, and a file that is not a report.
  nlohmann::json bad = before;
  bad["trials"][1]["q"].erase(0);
  const fs::path bad_path = temp_path("cli_evaluate_bad.json");
  std::ofstream(bad_path) << bad.dump();
  RunResult e = run(kFrogger + " evaluate " + bad_path.string());
  EXPECT_EQ(e.exit_status, 2) << e.output;
  EXPECT_THAT(e.output, HasSubstr("coordinates"));
  std::ofstream(bad_path, std::ios::trunc) << R"({"robot": "allegro_rh", "object_spec": "box"})";
  e = run(kFrogger + " evaluate " + bad_path.string());
  EXPECT_EQ(e.exit_status, 2) << e.output;
  EXPECT_THAT(e.output, HasSubstr("trials"));
  bad = before;
  bad["trials"][0]["R_ref"][0][0] = 7.0;
  std::ofstream(bad_path, std::ios::trunc) << bad.dump();
  e = run(kFrogger + " evaluate " + bad_path.string());
  EXPECT_EQ(e.exit_status, 2) << e.output;
  EXPECT_THAT(e.output, HasSubstr("trials[0].R_ref"));
  fs::remove(report);
  fs::remove(checked);
  fs::remove(bad_path);
}

TEST(CliRefine, BadInputExitsWithStatusTwoAndNamesTheOption) {
  struct Case {
    std::string arguments;
    std::string expected;  // in the one-line message
  };
  const std::vector<Case> cases{
      {"refine --robot no_such_robot --object sphere:0.04", "--robot"},
      {"refine --robot allegro_rh --object sphere:-0.04", "--object"},
      {"refine --robot allegro_rh --object box:0.1,0.1", "--object"},
      {"refine --robot allegro_rh --object /no/such/mesh.obj", "--object"},
      {"refine --robot allegro_rh --object sphere:0.04 --n 0", "--n"},
      {"refine --robot allegro_rh --object sphere:0.04 --method newton", "--method"},
      {"refine --robot allegro_rh --object sphere:0.04 --mu -1", "--mu"},
      {"refine --robot allegro_rh --object sphere:0.04 --bogus", "--bogus"},
      {"refine --robot allegro_rh", "--object"},
      {"refine --robot allegro_rh --object sphere:0.04 --n 1 --max-solves 1 --json /no/such/dir/out.json", "--json"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.arguments);
    const RunResult r = run(kFrogger + " " + c.arguments);
    EXPECT_EQ(r.exit_status, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.expected));
    EXPECT_THAT(r.output, HasSubstr("error"));
  }
  EXPECT_EQ(run(kFrogger + " refine --help").exit_status, 0);
}

TEST(CliRefine, TorqueReferenceIsAnOptionAndRecordedInTheReport) {
  const fs::path json_path = temp_path("cli_refine_torque_reference.json");
  fs::remove(json_path);
  const RunResult r = run(kFrogger + " refine --robot allegro_rh --object analytic_sphere --n 1 --seed 0" +
                          " --time-limit 10 --torque-reference origin --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(read_json(json_path)["options"]["torque_reference"], "origin");
  fs::remove(json_path);
  const RunResult bad = run(kFrogger + " refine --robot allegro_rh --object analytic_sphere --torque-reference centroid");
  EXPECT_EQ(bad.exit_status, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("--torque-reference"));
}

#ifdef FROGGER_BENCH_BINARY
TEST(FroggerBench, BothMethodsOnOneObjectWriteTheSummarySchema) {
  const fs::path json_path = temp_path("frogger_bench_sphere.json");
  fs::remove(json_path);
  const RunResult r = run(std::string(FROGGER_BENCH_BINARY) +
                          " --robot allegro_rh --objects builtin:analytic_sphere --trials 2 --methods frogger,wu" +
                          " --seed 1 --time-limit 3 --max-solves 4 --threads 2 --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("converged"));
  EXPECT_THAT(r.output, HasSubstr("analytic_sphere"));
  const nlohmann::json doc = read_json(json_path);
  for (const char* method : {"frogger", "wu"}) {
    SCOPED_TRACE(method);
    const nlohmann::json& summary = doc["summary"][method];
    EXPECT_EQ(summary["trials"], 2);
    // The fraction is the share of this method's trials that converged, trial by trial.
    int trials = 0, converged = 0;
    for (const nlohmann::json& trial : doc["trials"]) {
      if (trial["method"] != method) continue;
      ++trials;
      converged += trial["converged"].get<bool>() ? 1 : 0;
    }
    EXPECT_EQ(trials, 2);
    EXPECT_DOUBLE_EQ(summary["converged_fraction"].get<double>(), static_cast<double>(converged) / trials);
    for (const char* key : {"time_per_solve_s", "num_solves", "total_time_s", "l_norm", "eps"}) {
      for (const char* stat : {"median", "q1", "q3"}) EXPECT_TRUE(summary[key].contains(stat)) << key << stat;
    }
    EXPECT_LE(summary["num_solves"]["q3"].get<double>(), 4.0);  // --max-solves
  }
  ASSERT_EQ(doc["trials"].size(), 4u);
  for (const nlohmann::json& trial : doc["trials"]) {
    for (const char* key : {"object", "method", "converged", "num_solves", "total_time_s", "solve_times_s",
                            "l_norm", "eps", "violations"}) {
      EXPECT_TRUE(trial.contains(key)) << key;
    }
    EXPECT_EQ(trial["converged"].get<bool>(), within_default_tolerances(trial["violations"]));
    EXPECT_LE(trial["num_solves"].get<int>(), 4);  // --max-solves
    EXPECT_EQ(trial["solve_times_s"].size(), trial["num_solves"].get<std::size_t>());
    // Each solve says which constraint group its q* failed first ("" when feasible).
    ASSERT_EQ(trial["solves"].size(), trial["num_solves"].get<std::size_t>());
    for (const nlohmann::json& solve : trial["solves"]) {
      EXPECT_EQ(solve["first_violated"].get<std::string>().empty(), solve["feasible"].get<bool>());
      EXPECT_TRUE(solve.contains("normalized_min_weight"));
    }
    EXPECT_EQ(trial["solves"].back()["first_violated"], trial["first_violated"]);
  }
  fs::remove(json_path);
}

// An OBJ box [-h, h] (+ offset) times `scale`, outward faces.
std::string box_obj(double hx, double hy, double hz, double scale = 1.0) {
  std::ostringstream out;
  for (int i = 0; i < 8; ++i) {
    out << "v " << scale * ((i & 1) ? hx : -hx) << " " << scale * ((i & 2) ? hy : -hy) << " "
        << scale * ((i & 4) ? hz : -hz) << "\n";
  }
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    out << "f " << q[0] + 1 << " " << q[1] + 1 << " " << q[2] + 1 << "\n";
    out << "f " << q[0] + 1 << " " << q[2] + 1 << " " << q[3] + 1 << "\n";
  }
  return out.str();
}

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// One good object among broken ones, on two threads: the run finishes, the good object's
// results are all there, and every broken one's stage and reason are recorded, in the report
// and in the JSON-lines stream written as the trials came.
TEST(FroggerBench, BrokenObjectsAreRecordedAndTheRunGoesOn) {
  const fs::path root = temp_path("frogger_bench_broken_objects");
  fs::remove_all(root);
  write_text(root / "a_good" / "a_good.obj", box_obj(0.03, 0.025, 0.045));
  // Its convex decomposition in millimetres: 1000 times too large.
  write_text(root / "b_units" / "b_units.obj", box_obj(0.03, 0.025, 0.045));
  write_text(root / "b_units" / "collisions" / "b_units_col_0.obj", box_obj(0.03, 0.025, 0.045, 1000.0));
  // A flat sheet: no volume, no convex hull for the simulation.
  write_text(root / "c_sheet" / "c_sheet.obj", "v 0 0 0\nv 0.05 0 0\nv 0.05 0.05 0\nv 0 0.05 0\nf 1 2 3\nf 1 3 4\n");
  write_text(root / "d_broken" / "d_broken.obj", "v 0 0 0\nf 1 2 3\n");  // indices out of range
  const fs::path json_path = root / "bench.json";
#ifdef FROGGER_BENCH_WITH_SIM
  const std::string simulate = " --simulate";
#else
  const std::string simulate;
#endif
  const RunResult r = run(std::string(FROGGER_BENCH_BINARY) + " --robot allegro_rh --objects " + root.string() +
                          " --trials 2 --methods frogger --seed 0 --time-limit 5 --max-solves 2 --threads 2" +
                          simulate + " --json " + json_path.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("failure(s) recorded"));
  const nlohmann::json doc = read_json(json_path);
  EXPECT_EQ(doc["per_object"]["frogger"]["a_good"]["trials"], 2);
  int good_trials = 0;
  for (const nlohmann::json& trial : doc["trials"]) {
    if (trial["object"] != "a_good") continue;
    ++good_trials;
    EXPECT_FALSE(trial.contains("error")) << trial.dump();
#ifdef FROGGER_BENCH_WITH_SIM
    if (trial["converged"].get<bool>()) {
      EXPECT_TRUE(trial.contains("simulation")) << trial.dump();
    }
#endif
  }
  EXPECT_EQ(good_trials, 2);
  const auto failure_of = [&](const std::string& object) {
    for (const nlohmann::json& f : doc["failures"]) {
      if (f["object"] == object) return f;
    }
    return nlohmann::json();
  };
  const nlohmann::json broken = failure_of("d_broken");
  ASSERT_FALSE(broken.is_null()) << doc["failures"].dump();
  EXPECT_EQ(broken["stage"], "load");
  EXPECT_THAT(broken["reason"].get<std::string>(), HasSubstr("d_broken.obj"));
#ifdef FROGGER_BENCH_WITH_SIM
  const nlohmann::json units = failure_of("b_units");
  ASSERT_FALSE(units.is_null()) << doc["failures"].dump();
  EXPECT_EQ(units["stage"], "collision_geometry");
  EXPECT_THAT(units["reason"].get<std::string>(), HasSubstr("b_units_col_0.obj"));
  EXPECT_THAT(units["reason"].get<std::string>(), HasSubstr("wrong units"));
  const nlohmann::json sheet = failure_of("c_sheet");
  ASSERT_FALSE(sheet.is_null()) << doc["failures"].dump();
  EXPECT_EQ(sheet["stage"], "collision_geometry");
  // b_units' converged grasps were not simulated: counted as simulation errors, not as drops.
  const nlohmann::json& b_row = doc["per_object"]["frogger"]["b_units"];
  EXPECT_EQ(b_row["simulation_errors"], b_row["converged"]);
  EXPECT_EQ(b_row["simulated"], 0);
  for (const char* key : {"shaky_pickup_success", "shaky_pickup_success_converged", "gravity_success",
                          "gravity_success_converged"}) {
    EXPECT_TRUE(doc["summary"]["frogger"].contains(key)) << key;
  }
#endif

  // The stream: one line per trial (3 objects loaded x 2 trials) and per failure, the summary last.
  std::ifstream stream(json_path.string() + "l");
  ASSERT_TRUE(stream.good());
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(stream, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_FALSE(lines.empty());
  int trial_lines = 0, failure_lines = 0;
  for (const nlohmann::json& line : lines) {
    trial_lines += line["type"] == "trial" ? 1 : 0;
    failure_lines += line["type"] == "failure" ? 1 : 0;
  }
  EXPECT_EQ(trial_lines, 6);
  EXPECT_EQ(static_cast<std::size_t>(failure_lines), doc["failures"].size());
  EXPECT_EQ(lines.back()["type"], "summary");
  EXPECT_EQ(lines.back()["summary"], doc["summary"]);
  fs::remove_all(root);
}

TEST(FroggerBench, BadInputExitsWithStatusTwo) {
  std::vector<std::string> bad = {"--methods frogger,newton", "--objects /no/such/dir", "--robot nope",
                                  "--trials 0", "--objects builtin:nothing"};
#ifdef FROGGER_BENCH_WITH_SIM
  // --sim-option: an unknown field, a value that is no number or no boolean, one validation refuses.
  for (const char* setting : {"no_such_option=1", "controller_null_stiffness=stiff", "controller_null_stiffness=-1",
                              "run_gravity_test=maybe", "controller_null_stiffness"}) {
    bad.push_back(std::string("--simulate --sim-option ") + setting);
  }
#endif
  for (const std::string& arguments : bad) {
    SCOPED_TRACE(arguments);
    const RunResult r = run(std::string(FROGGER_BENCH_BINARY) + " " + arguments);
    EXPECT_EQ(r.exit_status, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("error"));
  }
}
#endif

}  // namespace
