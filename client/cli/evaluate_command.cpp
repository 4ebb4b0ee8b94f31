#include "evaluate_command.hpp"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "grasp_file.hpp"
#include "grasp_setting.hpp"
#include "object_spec.hpp"
#include "refine/grasp_validation.hpp"
#include "robot_spec.hpp"
#include "trial_json.hpp"
#ifdef FROGGER_REMOTE_MODE
#include "remote_connection.hpp"
#include "remote_models.hpp"
#include "terminal_progress.hpp"
#endif

namespace frogger::cli {
namespace {

struct EvaluateCommandOptions {
  std::string grasp_file;
  std::string robot;   // empty: the file's
  std::string object;  // empty: the file's
  std::string method;  // empty: the file's
  std::string json_path;
#ifdef FROGGER_REMOTE_MODE
  RemoteConnection connection;
#endif
};

struct CheckedGrasp {
  int index = 0;
  bool feasible = false;
  double normalized_min_weight = 0.0;
  double epsilon = -1.0;
  std::string first_violated;
  nlohmann::json record;
};

void print_table(const std::vector<CheckedGrasp>& checked, std::ostream& out) {
  out << std::right << std::setw(6) << "index" << std::setw(10) << "feasible" << std::setw(9) << "m*l*"
      << std::setw(11) << "eps" << "  first violated\n";
  int feasible = 0;
  for (const CheckedGrasp& c : checked) {
    feasible += c.feasible ? 1 : 0;
    out << std::setw(6) << c.index << std::setw(10) << (c.feasible ? "yes" : "no") << std::setw(9) << std::fixed
        << std::setprecision(3) << c.normalized_min_weight << std::setw(11) << std::scientific
        << std::setprecision(2) << c.epsilon << "  " << (c.first_violated.empty() ? "-" : c.first_violated)
        << "\n";
  }
  out << "summary: feasible " << feasible << "/" << checked.size() << "\n";
}

std::vector<CheckedGrasp> evaluate_locally(const GraspSetting& setting, const GraspFile& file) {
  GraspValidator validator(setting.scene);
  std::vector<CheckedGrasp> checked;
  for (const SavedGrasp& grasp : file.grasps) {
    const GraspEvaluation e = validator.evaluate(grasp.q, grasp.R_ref);
    CheckedGrasp c{grasp.index, e.feasible, e.normalized_min_weight, e.epsilon, e.first_violated,
                   evaluation_json(setting.scene->robot(), e)};
    c.record["index"] = grasp.index;
    c.record["feasible"] = e.feasible;
    checked.push_back(std::move(c));
  }
  return checked;
}

#ifdef FROGGER_REMOTE_MODE
std::vector<CheckedGrasp> evaluate_remotely(const EvaluateCommandOptions& o, const GraspSetting& setting,
                                            const GraspFile& file, const std::string& robot_spec,
                                            const std::string& object_spec) {
  const RobotModel& robot = setting.scene->robot();
  Client client(client_options(o.connection));
  v1::EvaluateRequest request;
  request.set_robot_id(remote_robot_id(client, robot_spec));
  request.set_object_id(remote_object_id(client, object_spec, file.scale));
  fill_pose(setting.scene->X_WO(), request.mutable_object_pose());
  fill_refine_options(setting.scene->options(), setting.on_table, request.mutable_options());
  for (const SavedGrasp& grasp : file.grasps) {
    const std::vector<double> q = canonical_q(robot, grasp.q, grasp.R_ref);
    request.add_grasps()->mutable_q()->mutable_values()->Assign(q.begin(), q.end());
  }
  // On a terminal: chunks of 16 grasps one after another with a progress line (an evaluation
  // does not depend on its batch, so the results are the same as from one request).
  std::vector<v1::GraspResult> results;
  TerminalProgress progress("evaluate", static_cast<std::size_t>(request.grasps_size()));
  if (!progress.active()) {
    results = client.evaluate(request);
  } else {
    constexpr int kChunk = 16;
    std::size_t feasible = 0;
    for (int start = 0; start < request.grasps_size(); start += kChunk) {
      v1::EvaluateRequest chunk = request;
      chunk.clear_grasps();
      for (int i = start; i < std::min(start + kChunk, request.grasps_size()); ++i) *chunk.add_grasps() = request.grasps(i);
      for (v1::GraspResult& r : client.evaluate(chunk)) {
        r.set_candidate_index(static_cast<std::uint32_t>(results.size()));
        if (r.feasible()) ++feasible;
        results.push_back(std::move(r));
      }
      progress.update(results.size(), feasible);
    }
  }
  std::vector<CheckedGrasp> checked;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const v1::GraspResult& r = results[i];
    checked.push_back({file.grasps[i].index, r.feasible(), r.normalized_min_weight(), r.epsilon(),
                       r.first_violated(), grasp_result_json(r)});
    checked.back().record["index"] = file.grasps[i].index;
  }
  return checked;
}
#endif

int run_evaluate(const EvaluateCommandOptions& o) {
  try {
    const GraspFile file = read_grasp_file(o.grasp_file);
    const std::string robot_spec = o.robot.empty() ? file.robot : o.robot;
    const std::string object_spec = o.object.empty() ? file.object_spec : o.object;
    const std::string method = o.method.empty() ? file.method : o.method;
    require(!robot_spec.empty(), "--robot: the grasp file names no robot; give one");
    require(!object_spec.empty(), "--object: the grasp file names no object; give one");
    const RefineOptions options = saved_refine_options(file, method);
    const RobotModelPtr robot = load_robot_spec(robot_spec, "--robot");
    const auto object = load_object_spec(object_spec, file.scale, "--object");
    const GraspSetting setting = make_grasp_setting(robot, object, options);
    for (const SavedGrasp& grasp : file.grasps) {
      require(grasp.q.size() == robot->nq(), o.grasp_file + ": grasp " + std::to_string(grasp.index) + " has " +
                                                 std::to_string(grasp.q.size()) + " coordinates, robot '" +
                                                 robot->name() + "' has " + std::to_string(robot->nq()));
    }

    std::vector<CheckedGrasp> checked;
    bool remote = false;
#ifdef FROGGER_REMOTE_MODE
    remote = !o.connection.server.empty();
    if (remote) checked = evaluate_remotely(o, setting, file, robot_spec, object_spec);
#endif
    if (!remote) checked = evaluate_locally(setting, file);
    std::cout << "frogger evaluate: " << file.grasps.size() << " grasp(s) from " << o.grasp_file << ", robot "
              << robot_spec << ", object " << object_spec << ", method " << method
              << (remote ? ", on the server" : ", in-process") << "\n";
    print_table(checked, std::cout);
    if (!o.json_path.empty()) {
      nlohmann::json records = nlohmann::json::array();
      for (const CheckedGrasp& c : checked) records.push_back(c.record);
      write_json_file({{"grasp_file", o.grasp_file},
                       {"robot", robot_spec},
                       {"object_spec", object_spec},
                       {"method", method},
                       {"evaluations", std::move(records)}},
                      o.json_path, "--json");
      std::cout << "wrote " << o.json_path << "\n";
    }
    return 0;
#ifdef FROGGER_REMOTE_MODE
  } catch (const ClientError& e) {
    std::cerr << "frogger evaluate: server error: " << e.what() << "\n";
    return 1;
#endif
  } catch (const InputError& e) {
    std::cerr << "frogger evaluate: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void add_evaluate_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<EvaluateCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "evaluate", "Check saved grasps (m*l*, eps, violations) without refining; --server: on a frogger server");
  command->add_option("grasps", o->grasp_file, "A JSON file written by `frogger refine --json`")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--robot", o->robot, "Robot (default: the file's)");
  command->add_option("--object", o->object, "Object spec (default: the file's)");
  command->add_option("--method", o->method, "frogger or wu (default: the file's)");
  command->add_option("--json", o->json_path, "Write the evaluations to this JSON file");
#ifdef FROGGER_REMOTE_MODE
  add_remote_options(*command, o->connection, /*server_optional=*/true);
#endif
  command->callback([o, &exit_status] { exit_status = run_evaluate(*o); });
}

}  // namespace frogger::cli
