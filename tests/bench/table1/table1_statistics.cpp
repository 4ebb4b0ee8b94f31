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
  std::vector<double> eps, l_norm, solve_times, solves, totals;
  for (const BenchRecord& record : records) {
    if (record.method != method || (object != "overall" && record.object != object)) continue;
    const TrialResult& trial = record.trial;
    ++row.trials;
    solves.push_back(trial.num_solves);
    totals.push_back(trial.total_time_s);
    solve_times.insert(solve_times.end(), trial.solve_times_s.begin(), trial.solve_times_s.end());
    if (!trial.feasible) continue;
    ++row.converged;
    eps.push_back(trial.result.evaluation.epsilon);
    l_norm.push_back(trial.result.evaluation.normalized_min_weight);
  }
  row.eps = cli::quartiles(eps);
  row.l_norm = cli::quartiles(l_norm);
  row.time_per_solve_s = cli::quartiles(solve_times);
  row.num_solves = cli::quartiles(solves);
  row.total_time_s = cli::quartiles(totals);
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
  out << "Table I: median (q1, q3); percentiles by linear interpolation; eps and m*l* over converged\n"
         "trials only; time per solve over every solve (SLSQP + check, no sampling); pick success\n"
         "not measured (needs a simulator).\n";
  const auto header = [&](const char* method, const char* object, const char* converged, const char* eps,
                          const char* l_norm, const char* tps, const char* solves, const char* total) {
    out << std::left << std::setw(9) << method << std::setw(22) << object << std::setw(18) << converged
        << std::setw(32) << eps << std::setw(22) << l_norm << std::setw(26) << tps << std::setw(18) << solves
        << total << "\n";
  };
  header("method", "object", "converged", "eps x1e3", "m*l*", "time per solve (ms)", "solves", "total time (s)");
  for (const Table1Row& row : rows) {
    const double percent = row.trials > 0 ? 100.0 * row.converged / row.trials : 0.0;
    const std::string converged =
        fixed(percent, 1) + "% (" + std::to_string(row.converged) + "/" + std::to_string(row.trials) + ")";
    header(row.method.c_str(), row.object.c_str(), converged.c_str(), quartiles_text(row.eps, 2, 1e3).c_str(),
           quartiles_text(row.l_norm, 2).c_str(), quartiles_text(row.time_per_solve_s, 1, 1e3).c_str(),
           quartiles_text(row.num_solves, 1).c_str(), quartiles_text(row.total_time_s, 3).c_str());
  }
}

nlohmann::json row_json(const Table1Row& row) {
  return {{"trials", row.trials},
          {"converged", row.converged},
          {"converged_fraction", row.trials > 0 ? static_cast<double>(row.converged) / row.trials : 0.0},
          {"time_per_solve_s", cli::quartiles_json(row.time_per_solve_s)},
          {"num_solves", cli::quartiles_json(row.num_solves)},
          {"total_time_s", cli::quartiles_json(row.total_time_s)},
          {"l_norm", cli::quartiles_json(row.l_norm)},
          {"eps", cli::quartiles_json(row.eps)}};
}

nlohmann::json table1_definitions() {
  return {{"converged", "the trial found a feasible grasp (independent check at q* passed)"},
          {"eps", "Ferrari-Canny epsilon of the reported grasp, converged trials only"},
          {"l_norm", "m*l* of the reported grasp, converged trials only"},
          {"time_per_solve_s", "every solve of every trial: SLSQP + independent check, without sampling"},
          {"num_solves", "initial guesses refined per trial, all trials"},
          {"total_time_s", "wall-clock time per trial incl. sampling, all trials"},
          {"percentiles", "linear interpolation between closest ranks (NumPy default, R type 7)"},
          {"pick_success", "not measured (needs a simulator)"}};
}

}  // namespace frogger::bench
