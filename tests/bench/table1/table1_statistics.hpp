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
//   pick success     the reported grasp passed the shaky pickup / all six gravity directions
//                    in MuJoCo, counted two ways: over all trials (a trial that did not
//                    converge is a failed pick; frogger-bench's historical figure) and over
//                    converged trials (the paper's Table I percentages); trials whose
//                    simulation could not run (a scene error, recorded with its reason) are
//                    left out of both denominators and counted as simulation errors;
//   errors           trials whose refinement threw (recorded with the reason; not converged);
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
  /// The physics check was asked for (--simulate): the row reports pick success even when no
  /// trial converged (0 of n).
  bool requested = false;
  bool simulated = false;  ///< false: not checked (no --simulate, the trial did not converge, or an error)
  bool shaky_pickup = false;
  bool gravity = false;
  /// Why the physics check of a converged trial could not run (empty: it ran or was not asked).
  std::string error;
};

/// One trial of one method on one object.
struct BenchRecord {
  std::string object;
  std::string method;  ///< "frogger" or "wu"
  TrialResult trial;
  PickOutcome pick;
  /// Why the trial's refinement failed with an exception (empty: it ran); such a trial counts
  /// as not converged.
  std::string error;
};

/// Where the solves of a row spent their time: means over every solve (ms per solve), so the
/// parts add up (kinematics + sdf + metric + collision ≤ callbacks; callbacks + nlopt = solve).
struct TimeSplit {
  int solves = 0;
  double sample_ms = 0.0, setup_ms = 0.0, kinematics_ms = 0.0, sdf_ms = 0.0, metric_ms = 0.0,
         collision_ms = 0.0, callbacks_ms = 0.0, nlopt_ms = 0.0, solve_ms = 0.0, check_ms = 0.0;
};

/// One line of Table I.
struct Table1Row {
  std::string method;
  std::string object;  ///< "overall" for all objects together
  int trials = 0;
  int converged = 0;
  int errors = 0;     ///< trials whose refinement threw
  int simulated = 0;  ///< converged trials whose grasp went through the physics check
  int simulation_errors = 0;  ///< converged trials whose physics check could not run
  int shaky_pickup_successes = 0;
  int gravity_successes = 0;
  bool pick_measured = false;  ///< --simulate was on: non-converged trials count as failures

  /// Denominators of the two pick-success rates (see the header comment).
  int pick_trials() const { return trials - simulation_errors; }
  int pick_converged_trials() const { return simulated; }
  cli::Quartiles eps;
  cli::Quartiles l_norm;
  cli::Quartiles time_per_solve_s;
  cli::Quartiles num_solves;
  cli::Quartiles total_time_s;
  cli::Quartiles iterations;              ///< SLSQP iterations per solve, every solve
  cli::Quartiles evaluations;             ///< objective evaluations per solve, every solve
  cli::Quartiles constraint_evaluations;  ///< constraint callbacks per solve, every solve
  TimeSplit split;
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

/// Prints "where the time goes": per row the solves' iterations and evaluations (medians) and
/// the mean time split per solve (ms): sampling, set-up, kinematics, SDF, LP (metric),
/// collision, NLopt's own work, SLSQP total and the independent check.
void print_time_split(const std::vector<Table1Row>& rows, std::ostream& out);

/// The JSON summary of one row: trials, converged, converged_fraction, errors and {median, q1,
/// q3, count} for time_per_solve_s, num_solves, total_time_s, l_norm, eps; with pick success
/// measured also simulated, simulation_errors, the success counts, shaky_pickup_success and
/// gravity_success (fractions of all trials) and shaky_pickup_success_converged and
/// gravity_success_converged (fractions of the simulated converged trials).
nlohmann::json row_json(const Table1Row& row);

/// The definitions above, for the JSON report.
nlohmann::json table1_definitions(bool pick_measured = false);

}  // namespace frogger::bench
