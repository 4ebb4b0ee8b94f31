#include "remote_refine_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/error.hpp"
#include "grasp_setting.hpp"
#include "object/builtin_objects.hpp"
#include "object_spec.hpp"
#include "percentiles.hpp"
#include "refine/trial_loop.hpp"
#include "remote_connection.hpp"
#include "robot/builtin_robots.hpp"
#include "robot_spec.hpp"

namespace frogger::cli {
namespace {

struct RemoteRefineOptions {
  RemoteConnection connection;
  std::string robot = "allegro_rh";
  std::string urdf;
  std::string hand;
  std::string object = "box";
  int num_candidates = 64;
  std::uint64_t seed = 0;
  std::string method = "frogger";
  int max_evaluations = 0;  // 0: the server's default
};

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void fill_pose(const Eigen::Isometry3d& X, v1::Pose* pose) {
  pose->mutable_position()->set_x(X.translation().x());
  pose->mutable_position()->set_y(X.translation().y());
  pose->mutable_position()->set_z(X.translation().z());
  const Eigen::Quaterniond q(X.rotation());
  pose->mutable_orientation()->set_w(q.w());
  pose->mutable_orientation()->set_x(q.x());
  pose->mutable_orientation()->set_y(q.y());
  pose->mutable_orientation()->set_z(q.z());
}

// The server's object id for a spec: built-ins by name, anything else registered.
std::string object_id(Client& client, const std::string& spec) {
  const std::vector<std::string> builtins = builtin_object_names();
  if (std::find(builtins.begin(), builtins.end(), spec) != builtins.end()) return spec;
  if (std::filesystem::exists(spec)) return client.register_object_file(spec);
  if (looks_like_primitive_spec(spec)) {
    const Primitive primitive = parse_primitive_spec(spec, "--object");
    (void)primitive;  // validated here; the server builds its own from the same numbers
    v1::RegisterObjectRequest request;
    const auto colon = spec.find(':');
    const std::string shape = spec.substr(0, colon);
    std::vector<double> numbers;
    std::stringstream rest(spec.substr(colon + 1));
    for (std::string token; std::getline(rest, token, ',');) numbers.push_back(std::stod(token));
    v1::Primitive* p = request.mutable_primitive();
    if (shape == "sphere") p->mutable_sphere()->set_radius(numbers.at(0));
    if (shape == "box") {
      p->mutable_box()->mutable_size()->set_x(numbers.at(0));
      p->mutable_box()->mutable_size()->set_y(numbers.at(1));
      p->mutable_box()->mutable_size()->set_z(numbers.at(2));
    }
    if (shape == "cylinder") {
      p->mutable_cylinder()->set_radius(numbers.at(0));
      p->mutable_cylinder()->set_length(numbers.at(1));
    }
    if (shape == "capsule") {
      p->mutable_capsule()->set_radius(numbers.at(0));
      p->mutable_capsule()->set_length(numbers.at(1));
    }
    if (shape == "ellipsoid") {
      p->mutable_ellipsoid()->mutable_semi_axes()->set_x(numbers.at(0));
      p->mutable_ellipsoid()->mutable_semi_axes()->set_y(numbers.at(1));
      p->mutable_ellipsoid()->mutable_semi_axes()->set_z(numbers.at(2));
    }
    return client.register_object(request);
  }
  throw InputError("--object: '" + spec + "' is neither a builtin name, a file nor a primitive spec");
}

// q in the API's canonical form: the base rotation vector absolute, R_WB = exp([ω]×).
std::vector<double> canonical_q(const RobotModel& robot, const InitialGuess& guess) {
  Eigen::VectorXd q = guess.q;
  if (robot.has_floating_base()) {
    const Eigen::Vector3d omega = q.segment<3>(3);
    const double angle = omega.norm();
    const Eigen::Matrix3d R_chart = angle > 0.0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                                : Eigen::Matrix3d::Identity();
    const Eigen::AngleAxisd R_WB(R_chart * guess.base.q_WB.normalized().toRotationMatrix());
    q.segment<3>(3) = R_WB.angle() * R_WB.axis();
  }
  return {q.data(), q.data() + q.size()};
}

int run_remote_refine(const RemoteRefineOptions& o) {
  try {
    require(o.num_candidates >= 1, "--n: must be at least 1");
    require(o.method == "frogger" || o.method == "wu", "--method: '" + o.method + "' is not a method (frogger, wu)");
    const RobotModelPtr robot = o.urdf.empty() ? load_robot_spec(o.robot, "--robot") : load_robot_files(o.urdf, o.hand);
    const auto object = load_object_spec(o.object, 1.0, "--object");
    RefineOptions options;
    options.method = o.method == "wu" ? RefineMethod::kWu : RefineMethod::kFrogger;
    const GraspSetting setting = make_grasp_setting(robot, object, options);

    Client client(client_options(o.connection));
    std::string robot_id = o.robot;
    if (!o.urdf.empty()) {
      robot_id = client.register_robot_files(o.urdf, o.hand);
    } else if (std::filesystem::exists(o.robot)) {
      throw InputError("--robot: remote mode takes a builtin robot name or --urdf with --hand");
    }

    v1::RefineRequest request;
    request.set_robot_id(robot_id);
    request.set_object_id(object_id(client, o.object));
    fill_pose(setting.scene->X_WO(), request.mutable_object_pose());
    request.mutable_options()->set_method(o.method == "wu" ? v1::METHOD_WU : v1::METHOD_FROGGER);
    request.mutable_options()->set_table(setting.on_table);
    request.mutable_options()->set_seed(o.seed);
    if (o.max_evaluations > 0) request.mutable_options()->set_max_evaluations(static_cast<std::uint32_t>(o.max_evaluations));

    SamplerWorkspace sampler_workspace(*robot);
    for (int i = 0; i < o.num_candidates; ++i) {
      std::mt19937_64 rng(candidate_seed(o.seed, static_cast<std::uint64_t>(i)));
      const InitialGuess guess = setting.sampler->sample(rng, sampler_workspace);
      const std::vector<double> q = canonical_q(*robot, guess);
      request.add_candidates()->mutable_q()->mutable_values()->Assign(q.begin(), q.end());
    }

    std::cout << "frogger remote-refine: " << o.connection.server << ", robot " << robot_id << ", object "
              << request.object_id() << (setting.on_table ? " on the table" : " at the origin") << ", "
              << o.num_candidates << " sampled candidate(s), seed " << o.seed << "\n";
    const auto start = std::chrono::steady_clock::now();
    const std::vector<v1::GraspResult> results = client.refine(request);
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
    std::cout << std::fixed << std::setprecision(4) << "summary: feasible " << feasible << "/" << results.size()
              << ", median m*l* " << (quality.empty() ? std::string("-") : std::to_string(median(quality)))
              << " (feasible), median time per candidate " << median(times) << " s, throughput "
              << std::setprecision(2) << static_cast<double>(results.size()) / wall_s << " candidates/s ("
              << std::setprecision(3) << wall_s << " s wall)\n";
    return 0;
  } catch (const ClientError& e) {
    std::cerr << "frogger remote-refine: server error: " << e.what() << "\n";
    return 1;
  } catch (const InputError& e) {
    std::cerr << "frogger remote-refine: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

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
  command->callback([o, &exit_status] { exit_status = run_remote_refine(*o); });
}

}  // namespace frogger::cli
