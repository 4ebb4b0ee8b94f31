#include "trial_json.hpp"

#include <cmath>
#include <fstream>

#include "common/error.hpp"

namespace frogger::cli {
namespace {

// nlohmann::json writes non-finite numbers as null already; be explicit for readers.
nlohmann::json number_json(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json point_json(const Eigen::Vector3d& p) {
  return nlohmann::json::array({number_json(p.x()), number_json(p.y()), number_json(p.z())});
}


}  // namespace

nlohmann::json vector_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json array = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) array.push_back(number_json(v[i]));
  return array;
}

nlohmann::json violations_json(const ConstraintViolations& v) {
  return {{"joint_limits", number_json(v.joint_limits)}, {"surface", number_json(v.surface)},
          {"collision", number_json(v.collision)},       {"min_weight", number_json(v.min_weight)},
          {"force_closure", number_json(v.force_closure)}, {"coupling", number_json(v.coupling)},
          {"edge_margin", number_json(v.edge_margin)}};
}

nlohmann::json quartiles_json(const Quartiles& q) {
  return {{"median", number_json(q.median)}, {"q1", number_json(q.q1)}, {"q3", number_json(q.q3)},
          {"count", q.count}};
}

nlohmann::json evaluation_json(const RobotModel& robot, const GraspEvaluation& e) {
  nlohmann::json contacts = nlohmann::json::array();
  const auto& tips = robot.fingertips();
  for (Eigen::Index i = 0; i < e.contact_points_O.cols(); ++i) {
    nlohmann::json contact;
    contact["fingertip"] = static_cast<std::size_t>(i) < tips.size() ? tips[static_cast<std::size_t>(i)].name : "";
    contact["p_O"] = point_json(e.contact_points_O.col(i));
    if (i < e.contact_normals_O.cols()) contact["n_O"] = point_json(e.contact_normals_O.col(i));
    if (i < e.surface_distances.size()) contact["s"] = number_json(e.surface_distances[i]);
    if (i < e.edge_margins.size()) contact["edge_margin"] = number_json(e.edge_margins[i]);
    contacts.push_back(std::move(contact));
  }
  return {{"l_norm", number_json(e.normalized_min_weight)},
          {"eps", number_json(e.epsilon)},
          {"epsilon_status", to_string(e.epsilon_status)},
          {"force_closure_residual", number_json(e.force_closure_residual)},
          {"violations", violations_json(e.violations)},
          {"first_violated", e.first_violated},
          {"worst_collision_pair", e.worst_collision_pair},
          {"contacts", std::move(contacts)}};
}

nlohmann::json refine_result_json(const RobotModel& robot, const RefineResult& r) {
  nlohmann::json json = evaluation_json(robot, r.evaluation);
  json["q"] = vector_json(r.q);
  json["q0"] = vector_json(r.q0);
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(point_json(r.R_ref.row(i).transpose()));
  json["R_ref"] = std::move(rows);
  const Eigen::Quaterniond& q_WB = r.base.q_WB;
  json["base"] = {{"p_WB", point_json(r.base.p_WB)},
                  {"q_WB_wxyz", {number_json(q_WB.w()), number_json(q_WB.x()), number_json(q_WB.y()),
                                 number_json(q_WB.z())}}};
  json["nlopt_status"] = r.nlopt_status;
  json["nlopt_status_name"] = r.nlopt_status_name;
  json["error_message"] = r.error_message;
  json["evaluations"] = r.evaluations;
  json["iterations"] = r.iterations;
  json["constraint_evaluations"] = r.constraint_evaluations;
  json["timings_s"] = timings_json(r.timings);
  json["point_evaluations"] = r.point_evaluations;
  json["lp_failures"] = r.lp_failures;
  json["solve_time_s"] = number_json(r.solve_time_s);
  json["validation_time_s"] = number_json(r.validation_time_s);
  return json;
}

nlohmann::json timings_json(const SolveTimings& t) {
  return {{"setup", number_json(t.setup_s)},         {"kinematics", number_json(t.kinematics_s)},
          {"sdf", number_json(t.sdf_s)},             {"metric", number_json(t.metric_s)},
          {"collision", number_json(t.collision_s)}, {"callbacks", number_json(t.callbacks_s)},
          {"nlopt", number_json(t.nlopt_s)}};
}

nlohmann::json solve_record_json(const SolveRecord& s) {
  return {{"iterations", s.iterations},
          {"evaluations", s.evaluations},
          {"constraint_evaluations", s.constraint_evaluations},
          {"feasible", s.feasible},
          {"first_violated", s.first_violated},
          {"normalized_min_weight", number_json(s.normalized_min_weight)},
          {"sample_time_s", number_json(s.sample_time_s)},
          {"solve_time_s", number_json(s.solve_time_s)},
          {"validation_time_s", number_json(s.validation_time_s)},
          {"timings_s", timings_json(s.timings)}};
}

nlohmann::json trial_json(const RobotModel& robot, const TrialResult& trial) {
  nlohmann::json json = refine_result_json(robot, trial.result);
  json["seed"] = trial.seed;
  json["feasible"] = trial.feasible;
  json["num_solves"] = trial.num_solves;
  json["total_time_s"] = number_json(trial.total_time_s);
  json["solve_times_s"] = trial.solve_times_s;
  json["sample_times_s"] = trial.sample_times_s;
  nlohmann::json solves = nlohmann::json::array();
  for (const SolveRecord& record : trial.solves) solves.push_back(solve_record_json(record));
  json["solves"] = std::move(solves);
  return json;
}

nlohmann::json parse_json_text(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ": not valid JSON (" + e.what() + ")");
  }
}

void write_json_file(const nlohmann::json& document, const std::string& path, const std::string& option) {
  std::ofstream stream(path);
  require(stream.good(), option + ": cannot open '" + path + "' for writing");
  // Names may come from file paths: replace invalid UTF-8 rather than fail the whole report.
  stream << document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  stream.close();
  require(!stream.fail(), option + ": writing '" + path + "' failed");
}

}  // namespace frogger::cli
