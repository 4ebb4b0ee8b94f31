#include "table1_statistics.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "trial_json.hpp"

namespace frogger::bench {
namespace {

std::string fixed(double value, int precision) {
  if (std::isnan(value)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value;
  return out.str();
}

// "median (q1, q3)" with every number multiplied by `factor`.
std::string quartiles_text(const cli::Quartiles& q, int precision, double factor = 1.0) {
  if (q.count == 0) return "-";
  return fixed(q.median * factor, precision) + " (" + fixed(q.q1 * factor, precision) + ", " +
         fixed(q.q3 * factor, precision) + ")";
}

}  // namespace

Table1Row table1_row(const std::vector<BenchRecord>& records, const std::string& method,
                     const std::string& object) {
  Table1Row row;
  row.method = method;
  row.object = object;
  std::vector<double> eps, l_norm, solve_times, solves, totals, iterations, evaluations, constraint_evaluations;
  TimeSplit& split = row.split;
  for (const BenchRecord& record : records) {
    if (record.method != method || (object != "overall" && record.object != object)) continue;
    const TrialResult& trial = record.trial;
    ++row.trials;
    row.errors += record.error.empty() ? 0 : 1;
    row.pick_measured = row.pick_measured || record.pick.requested || record.pick.simulated;
    row.simulation_errors += record.pick.error.empty() ? 0 : 1;
    if (record.pick.simulated) {
      ++row.simulated;
      row.shaky_pickup_successes += record.pick.shaky_pickup ? 1 : 0;
      row.gravity_successes += record.pick.gravity ? 1 : 0;
    }
    solves.push_back(trial.num_solves);
    totals.push_back(trial.total_time_s);
    solve_times.insert(solve_times.end(), trial.solve_times_s.begin(), trial.solve_times_s.end());
    for (const SolveRecord& s : trial.solves) {
      iterations.push_back(s.iterations);
      evaluations.push_back(s.evaluations);
      constraint_evaluations.push_back(s.constraint_evaluations);
      ++split.solves;
      split.sample_ms += 1e3 * s.sample_time_s;
      split.setup_ms += 1e3 * s.timings.setup_s;
      split.kinematics_ms += 1e3 * s.timings.kinematics_s;
      split.sdf_ms += 1e3 * s.timings.sdf_s;
      split.metric_ms += 1e3 * s.timings.metric_s;
      split.collision_ms += 1e3 * s.timings.collision_s;
      split.callbacks_ms += 1e3 * s.timings.callbacks_s;
      split.nlopt_ms += 1e3 * s.timings.nlopt_s;
      split.solve_ms += 1e3 * s.solve_time_s;
      split.check_ms += 1e3 * s.validation_time_s;
    }
    if (!trial.feasible) continue;
    ++row.converged;
    eps.push_back(trial.result.evaluation.epsilon);
    l_norm.push_back(trial.result.evaluation.normalized_min_weight);
  }
  row.pick_measured = row.pick_measured || row.simulated > 0 || row.simulation_errors > 0;
  row.eps = cli::quartiles(eps);
  row.l_norm = cli::quartiles(l_norm);
  row.time_per_solve_s = cli::quartiles(solve_times);
  row.num_solves = cli::quartiles(solves);
  row.total_time_s = cli::quartiles(totals);
  row.iterations = cli::quartiles(iterations);
  row.evaluations = cli::quartiles(evaluations);
  row.constraint_evaluations = cli::quartiles(constraint_evaluations);
  if (split.solves > 0) {
    const double n = split.solves;
    for (double* part : {&split.sample_ms, &split.setup_ms, &split.kinematics_ms, &split.sdf_ms, &split.metric_ms,
                         &split.collision_ms, &split.callbacks_ms, &split.nlopt_ms, &split.solve_ms, &split.check_ms}) {
      *part /= n;
    }
  }
  return row;
}

std::vector<Table1Row> table1_rows(const std::vector<BenchRecord>& records,
                                   const std::vector<std::string>& methods,
                                   const std::vector<std::string>& objects) {
  std::vector<Table1Row> rows;
  for (const std::string& method : methods) {
    rows.push_back(table1_row(records, method, "overall"));
    for (const std::string& object : objects) rows.push_back(table1_row(records, method, object));
  }
  return rows;
}

void print_table1(const std::vector<Table1Row>& rows, std::ostream& out) {
  bool pick = false;
  for (const Table1Row& row : rows) pick = pick || row.pick_measured;
  bool errors = false;
  for (const Table1Row& row : rows) errors = errors || row.errors > 0 || row.simulation_errors > 0;
  out << "Table I: median (q1, q3); percentiles by linear interpolation; eps and m*l* over converged\n"
         "trials only; time per solve over every solve (SLSQP + check, no sampling); "
      << (pick ? "pick success in MuJoCo\n(shaky pickup; six-gravity test) of all trials (non-converged = failed) "
                 "and of converged trials (conv., the paper's).\n"
               : "pick success\nnot measured (frogger-bench --simulate).\n");
  const auto count_text = [](int count, int trials) {
    const double percent = trials > 0 ? 100.0 * count / trials : 0.0;
    return fixed(percent, 1) + "% (" + std::to_string(count) + "/" + std::to_string(trials) + ")";
  };
  const auto line = [&](const std::string& method, const std::string& object, const std::string& converged,
                        const std::string& shaky, const std::string& shaky_converged, const std::string& gravity,
                        const std::string& gravity_converged, const std::string& eps, const std::string& l_norm,
                        const std::string& tps, const std::string& solves, const std::string& total,
                        const std::string& error_text) {
    out << std::left << std::setw(9) << method << std::setw(22) << object << std::setw(18) << converged;
    if (pick) {
      out << std::setw(18) << shaky << std::setw(20) << shaky_converged << std::setw(18) << gravity << std::setw(20)
          << gravity_converged;
    }
    out << std::setw(32) << eps << std::setw(22) << l_norm << std::setw(26) << tps << std::setw(18) << solves
        << std::setw(errors ? 24 : 0) << total;
    if (errors) out << error_text;
    out << "\n";
  };
  line("method", "object", "converged", "pick shaky", "pick shaky conv.", "pick 6-gravity", "6-gravity conv.",
       "eps x1e3", "m*l*", "time per solve (ms)", "solves", "total time (s)", "errors (refine/sim)");
  for (const Table1Row& row : rows) {
    line(row.method, row.object, count_text(row.converged, row.trials),
         row.pick_measured ? count_text(row.shaky_pickup_successes, row.pick_trials()) : "-",
         row.pick_measured ? count_text(row.shaky_pickup_successes, row.pick_converged_trials()) : "-",
         row.pick_measured ? count_text(row.gravity_successes, row.pick_trials()) : "-",
         row.pick_measured ? count_text(row.gravity_successes, row.pick_converged_trials()) : "-",
         quartiles_text(row.eps, 2, 1e3), quartiles_text(row.l_norm, 2), quartiles_text(row.time_per_solve_s, 1, 1e3),
         quartiles_text(row.num_solves, 1), quartiles_text(row.total_time_s, 3),
         std::to_string(row.errors) + "/" + std::to_string(row.simulation_errors));
  }
}

void print_time_split(const std::vector<Table1Row>& rows, std::ostream& out) {
  out << "Where the time goes: per solve, iterations (SLSQP, = gradient evaluations), objective and constraint\n"
         "evaluations as median (q1, q3); times as the mean per solve (ms) so they add up: kinematics + sdf + lp +\n"
         "collision <= callbacks, callbacks + nlopt = slsqp; sampling, set-up and the check are outside slsqp.\n";
  const auto line = [&](const std::vector<std::string>& cells) {
    out << std::left << std::setw(9) << cells[0] << std::setw(22) << cells[1];
    for (std::size_t i = 2; i < cells.size(); ++i) out << std::setw(i < 5 ? 20 : 10) << cells[i];
    out << "\n";
  };
  line({"method", "object", "iterations", "obj. evals", "constr. evals", "sample", "setup", "kinem.", "sdf", "lp",
        "collision", "callbacks", "nlopt", "slsqp", "check"});
  for (const Table1Row& row : rows) {
    const TimeSplit& t = row.split;
    line({row.method, row.object, quartiles_text(row.iterations, 0), quartiles_text(row.evaluations, 0),
          quartiles_text(row.constraint_evaluations, 0), fixed(t.sample_ms, 3), fixed(t.setup_ms, 3),
          fixed(t.kinematics_ms, 3), fixed(t.sdf_ms, 3), fixed(t.metric_ms, 3), fixed(t.collision_ms, 3),
          fixed(t.callbacks_ms, 3), fixed(t.nlopt_ms, 3), fixed(t.solve_ms, 3), fixed(t.check_ms, 3)});
  }
}

nlohmann::json row_json(const Table1Row& row) {
  nlohmann::json json = {{"trials", row.trials},
          {"converged", row.converged},
          {"converged_fraction", row.trials > 0 ? static_cast<double>(row.converged) / row.trials : 0.0},
          {"errors", row.errors},
          {"time_per_solve_s", cli::quartiles_json(row.time_per_solve_s)},
          {"num_solves", cli::quartiles_json(row.num_solves)},
          {"total_time_s", cli::quartiles_json(row.total_time_s)},
          {"l_norm", cli::quartiles_json(row.l_norm)},
          {"eps", cli::quartiles_json(row.eps)},
          {"iterations", cli::quartiles_json(row.iterations)},
          {"evaluations", cli::quartiles_json(row.evaluations)},
          {"constraint_evaluations", cli::quartiles_json(row.constraint_evaluations)},
          {"mean_time_per_solve_ms",
           {{"solves", row.split.solves},
            {"sample", row.split.sample_ms},
            {"setup", row.split.setup_ms},
            {"kinematics", row.split.kinematics_ms},
            {"sdf", row.split.sdf_ms},
            {"metric", row.split.metric_ms},
            {"collision", row.split.collision_ms},
            {"callbacks", row.split.callbacks_ms},
            {"nlopt", row.split.nlopt_ms},
            {"slsqp", row.split.solve_ms},
            {"check", row.split.check_ms}}}};
  if (row.pick_measured) {
    // A rate over no trials is undefined: null, not 0.
    const auto rate = [](int count, int trials) {
      return trials > 0 ? nlohmann::json(static_cast<double>(count) / trials) : nlohmann::json(nullptr);
    };
    json["simulated"] = row.simulated;
    json["simulation_errors"] = row.simulation_errors;
    json["shaky_pickup_successes"] = row.shaky_pickup_successes;
    json["gravity_successes"] = row.gravity_successes;
    json["shaky_pickup_success"] = rate(row.shaky_pickup_successes, row.pick_trials());
    json["gravity_success"] = rate(row.gravity_successes, row.pick_trials());
    json["shaky_pickup_success_converged"] = rate(row.shaky_pickup_successes, row.pick_converged_trials());
    json["gravity_success_converged"] = rate(row.gravity_successes, row.pick_converged_trials());
  }
  return json;
}

nlohmann::json table1_definitions(bool pick_measured) {
  return {{"converged", "the trial found a feasible grasp (independent check at q* passed)"},
          {"eps", "Ferrari-Canny epsilon of the reported grasp, converged trials only"},
          {"l_norm", "m*l* of the reported grasp, converged trials only"},
          {"time_per_solve_s", "every solve of every trial: SLSQP + independent check, without sampling"},
          {"num_solves", "initial guesses refined per trial, all trials"},
          {"total_time_s", "wall-clock time per trial incl. sampling, all trials"},
          {"iterations", "SLSQP iterations per solve (objective evaluations with a gradient), every solve"},
          {"evaluations", "objective evaluations per solve (incl. line-search steps), every solve"},
          {"constraint_evaluations", "constraint callback calls per solve (equality and inequality blocks), every solve"},
          {"mean_time_per_solve_ms", "mean over every solve (ms): sample (initial guess), setup (per-solve), kinematics, "
                                     "sdf, metric (wrench matrix + LP), collision (inside callbacks), callbacks, nlopt "
                                     "(slsqp - callbacks), slsqp (solve wall time), check (independent validation)"},
          {"percentiles", "linear interpolation between closest ranks (NumPy default, R type 7)"},
          {"errors", "trials whose refinement threw an exception (reason in failures; counted as not converged)"},
          {"pick_success", pick_measured ? "the reported grasp held in MuJoCo through the shaky pickup "
                                           "(shaky_pickup_*) / in all six gravity directions (gravity_*): "
                                           "*_success over all trials (non-converged = failed), "
                                           "*_success_converged over the simulated converged trials (the paper's "
                                           "percentages); trials whose simulation failed (simulation_errors, "
                                           "reason in failures) are in neither denominator; see options.simulation"
                                         : "not measured (frogger-bench --simulate)"}};
}

}  // namespace frogger::bench
