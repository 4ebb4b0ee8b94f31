#pragma once
// Table I of the FRoGGeR paper (method.md §9) from benchmark trials: per method, overall and
// per object, the converged fraction and medians with interquartile ranges of ε, m·l*, time per
// solve, solves and total time; with the physics check (frogger-bench --simulate) also pick
// success by the shaky pickup and by the six-gravity test.
//
// Definitions (also written into the JSON summary):
//   converged        the trial found a feasible grasp (the independent check at q* passed);
//   ε, m·l*          of the reported grasp, over converged trials only;
//   time per solve   every solve of every trial (SLSQP + independent check, without sampling);
//   solves, total    per trial, over all trials;
//   pick success     of all trials (a trial that did not converge is a failed pick, as in the
//                    paper): the reported grasp passed the shaky pickup / all six gravity
//                    directions in MuJoCo;
//   percentiles      linear interpolation between closest ranks (NumPy's default).

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "percentiles.hpp"
#include "refine/trial_loop.hpp"

namespace frogger::bench {

/// The physics check of a trial's grasp (frogger-bench --simulate).
struct PickOutcome {
  bool simulated = false;  ///< false: not checked (no --simulate, or the trial did not converge)
  bool shaky_pickup = false;
  bool gravity = false;
};

/// One trial of one method on one object.
struct BenchRecord {
  std::string object;
  std::string method;  ///< "frogger" or "wu"
  TrialResult trial;
  PickOutcome pick;
};

/// One line of Table I.
struct Table1Row {
  std::string method;
  std::string object;  ///< "overall" for all objects together
  int trials = 0;
  int converged = 0;
  int simulated = 0;  ///< trials whose grasp went through the physics check
  int shaky_pickup_successes = 0;
  int gravity_successes = 0;
  bool pick_measured = false;  ///< --simulate was on: non-converged trials count as failures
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

/// Prints the rows as an aligned text table headed by the definitions above (pick-success
/// columns when any row has them).
void print_table1(const std::vector<Table1Row>& rows, std::ostream& out);

/// The JSON summary of one row: trials, converged, converged_fraction and {median, q1, q3,
/// count} for time_per_solve_s, num_solves, total_time_s, l_norm, eps; with pick success
/// measured also simulated, shaky_pickup_success and gravity_success (fractions of trials).
nlohmann::json row_json(const Table1Row& row);

/// The definitions above, for the JSON report.
nlohmann::json table1_definitions(bool pick_measured = false);

}  // namespace frogger::bench
