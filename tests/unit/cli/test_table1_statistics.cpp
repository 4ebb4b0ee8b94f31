#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "table1_statistics.hpp"

namespace frogger::bench {
namespace {

BenchRecord make_record(const std::string& object, const std::string& method, bool feasible,
                        std::vector<double> solve_times, double l_norm, double eps) {
  BenchRecord record;
  record.object = object;
  record.method = method;
  record.trial.feasible = feasible;
  record.trial.num_solves = static_cast<int>(solve_times.size());
  double total = 0.0;
  for (double t : solve_times) total += t;
  record.trial.total_time_s = total + 0.001;  // sampling time
  record.trial.solve_times_s = std::move(solve_times);
  record.trial.result.evaluation.feasible = feasible;
  record.trial.result.evaluation.normalized_min_weight = l_norm;
  record.trial.result.evaluation.epsilon = eps;
  return record;
}

std::vector<BenchRecord> sample_records() {
  return {
      make_record("a", "frogger", true, {0.01}, 0.6, 5e-3),
      make_record("a", "frogger", true, {0.02, 0.03}, 0.5, 4e-3),
      make_record("b", "frogger", false, {0.04, 0.05, 0.06}, -1.0, -1.0),
      make_record("b", "frogger", true, {0.07}, 0.7, 6e-3),
      make_record("a", "wu", false, {0.1, 0.1}, 0.1, -1.0),
  };
}

TEST(Table1Statistics, OverallRowCountsAndQuartilesFollowTheDefinitions) {
  const Table1Row row = table1_row(sample_records(), "frogger", "overall");
  EXPECT_EQ(row.trials, 4);
  EXPECT_EQ(row.converged, 3);
  // m*l* and eps over converged trials only: {0.6, 0.5, 0.7}.
  EXPECT_EQ(row.l_norm.count, 3);
  EXPECT_DOUBLE_EQ(row.l_norm.median, 0.6);
  EXPECT_DOUBLE_EQ(row.l_norm.q1, 0.55);
  EXPECT_DOUBLE_EQ(row.l_norm.q3, 0.65);
  EXPECT_DOUBLE_EQ(row.eps.median, 5e-3);
  // Time per solve over every solve: {0.01, ..., 0.07}, 7 values, median 0.04.
  EXPECT_EQ(row.time_per_solve_s.count, 7);
  EXPECT_DOUBLE_EQ(row.time_per_solve_s.median, 0.04);
  EXPECT_DOUBLE_EQ(row.time_per_solve_s.q1, 0.025);
  // Solves per trial over all trials: {1, 2, 3, 1} -> median 1.5, q1 1, q3 2.25.
  EXPECT_DOUBLE_EQ(row.num_solves.median, 1.5);
  EXPECT_DOUBLE_EQ(row.num_solves.q1, 1.0);
  EXPECT_DOUBLE_EQ(row.num_solves.q3, 2.25);
}

TEST(Table1Statistics, PerObjectRowsAndMethodsAreSeparate) {
  const std::vector<Table1Row> rows = table1_rows(sample_records(), {"frogger", "wu"}, {"a", "b"});
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].object, "overall");
  EXPECT_EQ(rows[1].object, "a");
  EXPECT_EQ(rows[1].trials, 2);
  EXPECT_EQ(rows[2].converged, 1);
  EXPECT_EQ(rows[3].method, "wu");
  EXPECT_EQ(rows[3].trials, 1);
  EXPECT_EQ(rows[3].converged, 0);
  EXPECT_EQ(rows[3].l_norm.count, 0);  // nothing converged: no m*l* statistics
  EXPECT_EQ(rows[5].trials, 0);        // wu never ran on b
}

TEST(Table1Statistics, JsonHasTheSummarySchemaAndPrintingShowsEveryRow) {
  const Table1Row row = table1_row(sample_records(), "frogger", "overall");
  const nlohmann::json json = row_json(row);
  EXPECT_EQ(json["trials"], 4);
  EXPECT_DOUBLE_EQ(json["converged_fraction"].get<double>(), 0.75);
  for (const char* key : {"time_per_solve_s", "num_solves", "total_time_s", "l_norm", "eps"}) {
    SCOPED_TRACE(key);
    ASSERT_TRUE(json.contains(key));
    for (const char* stat : {"median", "q1", "q3"}) EXPECT_TRUE(json[key].contains(stat));
  }
  const nlohmann::json empty = row_json(table1_row(sample_records(), "wu", "overall"));
  EXPECT_TRUE(empty["eps"]["median"].is_null());

  std::ostringstream out;
  print_table1(table1_rows(sample_records(), {"frogger", "wu"}, {"a", "b"}), out);
  const std::string text = out.str();
  EXPECT_NE(text.find("75.0% (3/4)"), std::string::npos) << text;
  EXPECT_NE(text.find("0.60 (0.55, 0.65)"), std::string::npos) << text;
  EXPECT_NE(text.find("40.0 (25.0, 55.0)"), std::string::npos) << text;  // ms
  EXPECT_NE(text.find("linear interpolation"), std::string::npos);
}

TEST(Table1Statistics, PickSuccessIsCountedOverAllAndOverConvergedTrials) {
  std::vector<BenchRecord> records = sample_records();  // frogger: 4 trials, 3 converged
  for (BenchRecord& record : records) record.pick.requested = true;
  records[0].pick = {true, true, true, true, {}};    // converged, held in both tests
  records[1].pick = {true, true, false, true, {}};   // converged, dropped in the shake
  records[3].pick = {true, false, false, false, "MuJoCo: inertia must have positive eigenvalues"};
  BenchRecord thrown = make_record("b", "frogger", false, {}, -1.0, -1.0);
  thrown.error = "refine: boom";
  thrown.pick.requested = true;
  records.push_back(thrown);
  const Table1Row row = table1_row(records, "frogger", "overall");
  EXPECT_EQ(row.trials, 5);
  EXPECT_EQ(row.converged, 3);
  EXPECT_EQ(row.errors, 1);
  EXPECT_EQ(row.simulated, 2);
  EXPECT_EQ(row.simulation_errors, 1);
  const nlohmann::json json = row_json(row);
  // Over all trials (non-converged = failed), without the one whose simulation failed: 1/4, 2/4.
  EXPECT_DOUBLE_EQ(json["shaky_pickup_success"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(json["gravity_success"].get<double>(), 0.5);
  // Over the simulated converged trials (the paper's): 1/2, 2/2.
  EXPECT_DOUBLE_EQ(json["shaky_pickup_success_converged"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(json["gravity_success_converged"].get<double>(), 1.0);
  EXPECT_EQ(json["errors"], 1);
  EXPECT_EQ(json["simulation_errors"], 1);
  // Asked for but nothing converged: 0 of n, not "not measured".
  const Table1Row wu = table1_row(records, "wu", "overall");
  EXPECT_TRUE(wu.pick_measured);
  EXPECT_DOUBLE_EQ(row_json(wu)["shaky_pickup_success"].get<double>(), 0.0);
  EXPECT_TRUE(row_json(wu)["shaky_pickup_success_converged"].is_null());
  std::ostringstream out;
  print_table1(table1_rows(records, {"frogger"}, {"a", "b"}), out);
  EXPECT_NE(out.str().find("25.0% (1/4)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("50.0% (1/2)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("1/1"), std::string::npos) << out.str();  // errors refine/sim
}

}  // namespace
}  // namespace frogger::bench
