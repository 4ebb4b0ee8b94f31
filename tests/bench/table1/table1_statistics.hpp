#pragma once
// Table I of the FRoGGeR paper (method.md §9) from benchmark trials: per method, overall and
// per object, the converged fraction and medians with interquartile ranges of ε, m·l*, time per
// solve, solves and total time. Pick success needs a simulator and is not reported.
//
// Definitions (also written into the JSON summary):
//   converged        the trial found a feasible grasp (the independent check at q* passed);
//   ε, m·l*          of the reported grasp, over converged trials only;
//   time per solve   every solve of every trial (SLSQP + independent check, without sampling);
//   solves, total    per trial, over all trials;
//   percentiles      linear interpolation between closest ranks (NumPy's default).

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "percentiles.hpp"
#include "refine/trial_loop.hpp"

namespace frogger::bench {

/// One trial of one method on one object.
struct BenchRecord {
  std::string object;
  std::string method;  ///< "frogger" or "wu"
  TrialResult trial;
};

/// One line of Table I.
struct Table1Row {
  std::string method;
  std::string object;  ///< "overall" for all objects together
  int trials = 0;
  int converged = 0;
  cli::Quartiles eps;
  cli::Quartiles l_norm;
  cli::Quartiles time_per_solve_s;
  cli::Quartiles num_solves;
  cli::Quartiles total_time_s;
};

/// The row of the records with this method and (unless `object` is "overall") this object.
Table1Row table1_row(const std::vector<BenchRecord>& records, const std::string& method,
                     const std::string& object);

/// Rows in print order: for each method its overall row, then one row per object.
std::vector<Table1Row> table1_rows(const std::vector<BenchRecord>& records,
                                   const std::vector<std::string>& methods,
                                   const std::vector<std::string>& objects);

/// Prints the rows as an aligned text table headed by the definitions above.
void print_table1(const std::vector<Table1Row>& rows, std::ostream& out);

/// The JSON summary of one row: trials, converged, converged_fraction and {median, q1, q3,
/// count} for time_per_solve_s, num_solves, total_time_s, l_norm, eps.
nlohmann::json row_json(const Table1Row& row);

/// The definitions above, for the JSON report.
nlohmann::json table1_definitions();

}  // namespace frogger::bench
