#include "remote_refine_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "grasp_setting.hpp"
#include "npy_matrix.hpp"
#include "npz_archive.hpp"
#include "terminal_progress.hpp"
#include "object_spec.hpp"
#include "percentiles.hpp"
#include "refine/trial_loop.hpp"
#include "remote_connection.hpp"
#include "remote_models.hpp"
#include "robot_spec.hpp"
#include "trial_json.hpp"

namespace frogger::cli {
namespace {

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void print_result_line(const v1::GraspResult& result, std::ostream& out) {
  out << std::setw(6) << result.candidate_index() << std::setw(10) << (result.feasible() ? "yes" : "no")
      << std::setw(9) << std::fixed << std::setprecision(3) << result.normalized_min_weight() << std::setw(11)
      << std::scientific << std::setprecision(2) << result.epsilon() << std::setw(10) << std::fixed
      << std::setprecision(4) << result.solve_time() + result.validation_time() << "  "
      << (result.first_violated().empty() ? std::string("-") : result.first_violated()) << "\n";
}

// {"candidates": [[q...], ...]}, a .npy array (N, nq) of float64/float32 (numpy.save) or a .npz
// archive (numpy.savez / savez_compressed) with the array "candidates" (or only one array): each
// q in the canonical order with nq finite entries.
std::vector<std::vector<double>> read_candidates(const std::string& path, int nq) {
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), "--candidates: cannot open '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  const bool npz = path.size() >= 4 && path.compare(path.size() - 4, 4, ".npz") == 0;
  if (npz || (path.size() >= 4 && path.compare(path.size() - 4, 4, ".npy") == 0)) {
    const std::string source = "--candidates: '" + path + "'";
    const Eigen::MatrixXd rows = npz ? npz_candidates(path, source) : parse_npy_matrix(text.str(), source);
    require(rows.cols() == nq, "--candidates: '" + path + "' has rows of " + std::to_string(rows.cols()) +
                                   " values, the robot has nq = " + std::to_string(nq));
    std::vector<std::vector<double>> candidates;
    for (Eigen::Index i = 0; i < rows.rows(); ++i) {
      std::vector<double> q;
      for (Eigen::Index j = 0; j < rows.cols(); ++j) {
        require(std::isfinite(rows(i, j)), "--candidates: candidates[" + std::to_string(i) + "][" +
                                               std::to_string(j) + "]: not a finite number");
        q.push_back(rows(i, j));
      }
      candidates.push_back(std::move(q));
    }
    return candidates;
  }
  const nlohmann::json document = parse_json_text(text.str(), "--candidates " + path);
  require(document.is_object() && document.contains("candidates") && document["candidates"].is_array() &&
              !document["candidates"].empty(),
          "--candidates: '" + path + "' needs a non-empty array \"candidates\"");
  std::vector<std::vector<double>> candidates;
  for (std::size_t i = 0; i < document["candidates"].size(); ++i) {
    const nlohmann::json& row = document["candidates"][i];
    const std::string where = "--candidates: candidates[" + std::to_string(i) + "]";
    require(row.is_array() && static_cast<int>(row.size()) == nq,
            where + " must have " + std::to_string(nq) + " numbers");
    std::vector<double> q;
    for (const nlohmann::json& value : row) {
      require(value.is_number() && std::isfinite(value.get<double>()), where + ": entries must be finite numbers");
      q.push_back(value.get<double>());
    }
    candidates.push_back(std::move(q));
  }
  return candidates;
}

// One Refine RPC, or on a terminal the same candidates through RefineStream with a progress
// line: a candidate's seed is its position in the request either way, so the results agree.
std::vector<v1::GraspResult> refine_with_progress(Client& client, const v1::RefineRequest& request) {
  TerminalProgress progress("refine", static_cast<std::size_t>(request.candidates_size()));
  if (!progress.active()) return client.refine(request);
  v1::RefineSetup setup;
  setup.set_robot_id(request.robot_id());
  setup.set_object_id(request.object_id());
  *setup.mutable_object_pose() = request.object_pose();
  *setup.mutable_options() = request.options();
  std::vector<v1::GraspResult> results(static_cast<std::size_t>(request.candidates_size()));
  std::size_t done = 0;
  std::size_t feasible = 0;
  const std::vector<v1::Candidate> candidates(request.candidates().begin(), request.candidates().end());
  client.refine_stream(setup, candidates, 32, [&](const v1::RefineStreamResponse& answer) {
    const std::size_t index = answer.candidate_index();
    require(index < results.size(), "refine: the server answered candidate " + std::to_string(index) +
                                        " of " + std::to_string(results.size()));
    v1::GraspResult& result = results[index];
    if (answer.has_result()) {
      result = answer.result();
    } else {
      result.set_candidate_index(answer.candidate_index());
      *result.mutable_error() = answer.error();
    }
    ++done;
    if (result.feasible()) ++feasible;
    progress.update(done, feasible);
  });
  return results;
}

void fill_options(const RemoteRefineOptions& o, bool on_table, v1::RefineOptions* options) {
  options->set_method(o.method == "wu" ? v1::METHOD_WU : v1::METHOD_FROGGER);
  options->set_table(on_table);
  options->set_seed(o.seed);
  if (o.friction_coefficient > 0.0) options->set_friction_coefficient(o.friction_coefficient);
  if (o.max_evaluations > 0) options->set_max_evaluations(static_cast<std::uint32_t>(o.max_evaluations));
  if (o.max_solves_per_trial > 0) {
    options->set_max_solves_per_trial(static_cast<std::uint32_t>(o.max_solves_per_trial));
  }
  if (o.edge_margin > 0.0) options->set_edge_margin(o.edge_margin);
  if (o.torques_about_origin) options->set_torque_reference(v1::TORQUE_REFERENCE_OBJECT_ORIGIN);
}

}  // namespace

int run_remote_refine(const RemoteRefineOptions& o) {
  const char* name = o.mode == RemoteMode::kGenerate ? "generate" : "refine";
  try {
    require(o.num_candidates >= 1, "--n: must be at least 1");
    require(o.method == "frogger" || o.method == "wu", "--method: '" + o.method + "' is not a method (frogger, wu)");
    require(o.time_limit_s >= 0.0, "--time-limit: must be > 0");
    require(o.max_solves_per_trial >= 0, "--max-solves: must be at least 0");
    require(o.mode == RemoteMode::kGenerate || o.max_solves_per_trial == 0,
            "--max-solves: a remote refine makes exactly one solve per candidate; the limit applies "
            "to generate (resampling until feasible), not to refine --server");
    const RobotModelPtr robot = o.urdf.empty() ? load_robot_spec(o.robot, "--robot") : load_robot_files(o.urdf, o.hand);
    const bool from_cloud = !o.cloud.path.empty();
    // A cloud is reconstructed here too (the same code as the server's, so the same surface):
    // the candidates are sampled on it.
    const auto object_model = from_cloud ? load_cloud_spec(o.cloud, o.scale) : load_object_spec(o.object, o.scale, "--object");
    std::cout << describe_reconstruction(*object_model);
    RefineOptions options;
    options.method = o.method == "wu" ? RefineMethod::kWu : RefineMethod::kFrogger;
    const GraspSetting setting = make_grasp_setting(robot, object_model, options);

    Client client(client_options(o.connection));
    const std::string robot_id =
        o.urdf.empty() ? remote_robot_id(client, o.robot) : client.register_robot_files(o.urdf, o.hand);
    std::string object;
    if (from_cloud) {
      object = remote_cloud_id(client, o.cloud, o.scale);
    } else {
      object = remote_object_id(client, o.object, o.scale);
    }

    std::cout << "frogger " << name << " (remote): " << o.connection.server << ", robot " << robot_id
              << ", object " << object << (setting.on_table ? " on the table" : " at the origin") << ", "
              << o.num_candidates
              << (o.mode == RemoteMode::kGenerate ? " feasible grasp(s) wanted" : " sampled candidate(s)")
              << ", seed " << o.seed << "\n";
    std::cout << std::right << std::setw(6) << "index" << std::setw(10) << "feasible" << std::setw(9) << "m*l*"
              << std::setw(11) << "eps" << std::setw(10) << "time s" << "  first violated\n";

    const auto start = std::chrono::steady_clock::now();
    std::vector<v1::GraspResult> results;
    std::vector<std::uint32_t> solves;  // generate: solves of each grasp's trial
    if (o.mode == RemoteMode::kGenerate) {
      v1::GenerateRequest request;
      request.set_robot_id(robot_id);
      request.set_object_id(object);
      fill_pose(setting.scene->X_WO(), request.mutable_object_pose());
      fill_options(o, setting.on_table, request.mutable_options());
      request.set_num_grasps(static_cast<std::uint32_t>(o.num_candidates));
      if (o.time_limit_s > 0.0) request.set_time_limit(o.time_limit_s);
      for (const v1::GenerateResponse& grasp : client.generate(request, [](const v1::GenerateResponse& g) {
             print_result_line(g.result(), std::cout);
           })) {
        results.push_back(grasp.result());
        solves.push_back(grasp.solves());
      }
    } else {
      v1::RefineRequest request;
      request.set_robot_id(robot_id);
      request.set_object_id(object);
      fill_pose(setting.scene->X_WO(), request.mutable_object_pose());
      fill_options(o, setting.on_table, request.mutable_options());
      if (!o.candidates_path.empty()) {
        for (const std::vector<double>& q : read_candidates(o.candidates_path, robot->nq())) {
          request.add_candidates()->mutable_q()->mutable_values()->Assign(q.begin(), q.end());
        }
      }
      SamplerWorkspace sampler_workspace(*robot);
      for (int i = 0; o.candidates_path.empty() && i < o.num_candidates; ++i) {
        std::mt19937_64 rng(candidate_seed(o.seed, static_cast<std::uint64_t>(i)));
        const InitialGuess guess = setting.sampler->sample(rng, sampler_workspace);
        const std::vector<double> q = canonical_q(*robot, guess.q, guess.base.q_WB.normalized().toRotationMatrix());
        request.add_candidates()->mutable_q()->mutable_values()->Assign(q.begin(), q.end());
      }
      results = refine_with_progress(client, request);
      for (const v1::GraspResult& result : results) print_result_line(result, std::cout);
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::vector<double> quality;
    std::vector<double> times;
    int feasible = 0;
    for (const v1::GraspResult& result : results) {
      times.push_back(result.solve_time() + result.validation_time());
      if (result.feasible()) {
        ++feasible;
        quality.push_back(result.normalized_min_weight());
      }
    }
    std::ostringstream median_quality;
    median_quality << std::fixed << std::setprecision(3) << median(quality);
    std::cout << std::fixed << std::setprecision(4) << "summary: feasible " << feasible << "/" << results.size()
              << ", median m*l* " << (quality.empty() ? std::string("-") : median_quality.str())
              << " (feasible), median time per candidate " << median(times) << " s, throughput "
              << std::setprecision(2) << static_cast<double>(results.size()) / wall_s << " candidates/s ("
              << std::setprecision(3) << wall_s << " s wall)\n";
    if (!o.json_path.empty()) {
      nlohmann::json document;
      document["server"] = o.connection.server;
      document["mode"] = name;
      document["robot"] = robot_id;
      document["object"] = object;
      document["object_spec"] = o.object;
      document["method"] = o.method;
      document["seed"] = o.seed;
      // What `frogger evaluate` needs to check the grasps again as they were refined.
      document["options"] = {{"scale", o.scale},
                             {"edge_margin", o.edge_margin},
                             {"torque_reference", o.torques_about_origin ? "origin" : "com"}};
      document["coordinate_names"] = robot->coordinate_names();
      nlohmann::json records = nlohmann::json::array();
      for (std::size_t i = 0; i < results.size(); ++i) {
        records.push_back(grasp_result_json(results[i]));
        if (i < solves.size()) records.back()["solves"] = solves[i];
      }
      document["results"] = std::move(records);
      write_json_file(document, o.json_path, "--json");
      std::cout << "wrote " << o.json_path << "\n";
    }
    return 0;
  } catch (const ClientError& e) {
    std::cerr << "frogger " << name << ": server error: " << e.what() << "\n";
    return 1;
  } catch (const InputError& e) {
    std::cerr << "frogger " << name << ": error: " << e.what() << "\n";
    return 2;
  }
}


void add_remote_refine_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<RemoteRefineOptions>();
  CLI::App* command = app.add_subcommand(
      "remote-refine", "sample candidates in-process, refine them as one batch on a frogger server");
  add_remote_options(*command, o->connection);
  command->add_option("--robot", o->robot, "builtin robot name (the server's id)")->capture_default_str();
  command->add_option("--urdf", o->urdf, "URDF file to register (with --hand)");
  command->add_option("--hand", o->hand, "hand spec JSON to register (with --urdf)");
  command->add_option("--object", o->object, "builtin object name, mesh file or primitive spec")
      ->capture_default_str();
  command->add_option("--n", o->num_candidates, "number of sampled candidates")->capture_default_str();
  command->add_option("--seed", o->seed, "seed of the sampler and the solves")->capture_default_str();
  command->add_option("--method", o->method, "frogger or wu")->capture_default_str();
  command->add_option("--max-evaluations", o->max_evaluations, "NLopt maxeval (0: server default)")
      ->capture_default_str();
  command->add_option("--json", o->json_path, "write the server's results to this JSON file");
  command->callback([o, &exit_status] { exit_status = run_remote_refine(*o); });
}

}  // namespace frogger::cli
