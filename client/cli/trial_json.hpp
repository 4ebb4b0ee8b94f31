#pragma once
// JSON records of refinement results, shared by `frogger refine` and frogger-bench. Units: SI
// (m, rad, s); points and normals in the object frame O; q in the robot's canonical order
// (RobotModel::coordinate_names()). NaN and ±inf are written as null (JSON has no such number).

#include <nlohmann/json.hpp>

#include "percentiles.hpp"
#include "refine/grasp_validation.hpp"
#include "refine/refine_result.hpp"
#include "refine/trial_loop.hpp"
#include "robot/robot_model.hpp"

namespace frogger::cli {

/// {"joint_limits", "surface", "collision", "min_weight", "force_closure", "coupling"}.
nlohmann::json violations_json(const ConstraintViolations& violations);

/// {"median", "q1", "q3", "count"}.
nlohmann::json quartiles_json(const Quartiles& quartiles);

/// Everything the independent check found: l_norm (m·l*), eps (ε), the force-closure residual,
/// violations, first violated group and one entry per fingertip (name, p_O, n_O, s).
nlohmann::json evaluation_json(const RobotModel& robot, const GraspEvaluation& evaluation);

/// A solve's time split (s): setup, kinematics, sdf, metric, collision, callbacks, nlopt.
nlohmann::json timings_json(const SolveTimings& timings);

/// One solve of a trial: iterations, evaluations, constraint_evaluations, feasible,
/// sample/solve/validation times and timings_s.
nlohmann::json solve_record_json(const SolveRecord& record);

/// One solve: q*, q0, R_ref (rows), base pose X_WB, NLopt status and counters (evaluations,
/// iterations, constraint_evaluations), times (timings_s: the split), and evaluation_json()
/// merged in.
nlohmann::json refine_result_json(const RobotModel& robot, const RefineResult& result);

/// One trial: seed (the trial's own, see candidate_seed), feasible, num_solves, total_time_s,
/// solve_times_s, sample_times_s, solves (solve_record_json() of each), and
/// refine_result_json() of its reported solve merged in.
nlohmann::json trial_json(const RobotModel& robot, const TrialResult& trial);

/// An Eigen vector as a JSON array.
nlohmann::json vector_json(const Eigen::Ref<const Eigen::VectorXd>& v);

/// Parses `text` and throws InputError naming `source` if it is not JSON.
nlohmann::json parse_json_text(const std::string& text, const std::string& source);

/// Writes `document` (indented) to `path`; InputError naming `option` if it cannot.
void write_json_file(const nlohmann::json& document, const std::string& path, const std::string& option);

}  // namespace frogger::cli
