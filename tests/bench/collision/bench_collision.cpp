// evaluate() with gradients: allegro_rh around a sphere, a box, a mesh box and the YCB hammer
// (when ../shared is present) at grasp-like configurations (a fingertip within a few mm of the
// surface, the other links nearby); fr3_allegro_rh with the table and an object on it.

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "collision/collision_evaluator.hpp"
#include "collision/collision_scene.hpp"
#include "object/builtin_objects.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

// Fingertip `tip` placed `offset` outside the surface along a random direction.
Eigen::VectorXd grasp_like(const RobotModel& robot, const ObjectModel& object, KinematicsData& kin,
                           std::mt19937& rng, int tip, double offset) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd q = robot.nominal_q();
  for (int i = robot.num_base_coordinates(); i < robot.nq(); ++i) {
    q[i] = std::clamp(q[i] + 0.3 * unit(rng), robot.q_lower()[i], robot.q_upper()[i]);
  }
  for (int i = 3; i < 6; ++i) q[i] = std::numbers::pi * unit(rng);
  q.head<3>().setZero();
  forward_kinematics(robot, kin, q);
  const Fingertip& f = robot.fingertips()[static_cast<size_t>(tip)];
  const Eigen::Vector3d p_tip = point_position(kin, f.link, f.p_LC);
  const Eigen::Vector3d center = 0.5 * (object.bounding_box().lower + object.bounding_box().upper);
  Eigen::Vector3d p = center + 0.2 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
  SdfResult sdf;
  for (int iteration = 0; iteration < 4; ++iteration) {
    object.query(p, SdfQueryOptions{HessianMethod::kNone, nullptr}, sdf);
    p -= sdf.distance * sdf.gradient;
  }
  q.head<3>() = p + offset * sdf.gradient - p_tip;
  return q;
}

void run(benchmark::State& state, const RobotModelPtr& robot,
         const std::shared_ptr<const ObjectModel>& object, const Eigen::Isometry3d& X_WO,
         bool table, const std::vector<Eigen::VectorXd>& configurations) {
  CollisionSettings settings;
  settings.table = table;
  auto scene = std::make_shared<CollisionScene>(robot, object, X_WO, settings);
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  std::vector<KinematicsData> kinematics(configurations.size(), kin);
  for (size_t i = 0; i < configurations.size(); ++i) {
    forward_kinematics(*robot, kinematics[i], configurations[i]);
  }
  Eigen::VectorXd g(scene->num_constraints());
  Eigen::MatrixXd dg(scene->num_constraints(), robot->nq());
  size_t i = 0;
  double active = 0.0, active_object = 0.0, cover_queries = 0.0;
  for (auto _ : state) {
    evaluator.evaluate(kinematics[i], g, &dg);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(dg.data());
    for (size_t k = 0; k < evaluator.witnesses().size(); ++k) {
      const bool on = evaluator.witnesses()[k].active;
      active += on ? 1.0 : 0.0;
      active_object += on && scene->pairs()[k].kind == PairKind::kObject ? 1.0 : 0.0;
    }
    cover_queries += evaluator.last_cover_sdf_queries();
    i = (i + 1) % configurations.size();
  }
  state.counters["pairs"] = scene->num_constraints();
  state.counters["active_pairs"] =
      benchmark::Counter(active, benchmark::Counter::kAvgIterations);
  state.counters["active_object_pairs"] =
      benchmark::Counter(active_object, benchmark::Counter::kAvgIterations);
  // SDF queries the sphere covers of non-sphere shapes spent (mesh objects only).
  state.counters["cover_queries"] =
      benchmark::Counter(cover_queries, benchmark::Counter::kAvgIterations);
}

void bench_hand(benchmark::State& state, std::shared_ptr<const ObjectModel> object) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  KinematicsData kin(*robot);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(-0.002, 0.004);
  std::vector<Eigen::VectorXd> configurations;
  for (int c = 0; c < 32; ++c) {
    configurations.push_back(grasp_like(*robot, *object, kin, rng, c % 4, offset(rng)));
  }
  run(state, robot, object, Eigen::Isometry3d::Identity(), false, configurations);
  state.SetLabel(object->name() + ", " + std::to_string(object->mesh().faces.size()) +
                 " triangles");
}

void BM_AllegroSphere(benchmark::State& state) {
  bench_hand(state, load_builtin_object("analytic_sphere"));
}
void BM_AllegroBox(benchmark::State& state) { bench_hand(state, load_builtin_object("analytic_box")); }
void BM_AllegroMeshBox(benchmark::State& state) { bench_hand(state, load_builtin_object("box")); }
void BM_AllegroHammer(benchmark::State& state) {
  const std::filesystem::path path =
      std::filesystem::path(FROGGER_SHARED_DIR) / "ycb" / "048_hammer" / "048_hammer.obj";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/ycb/048_hammer is absent");
    return;
  }
  bench_hand(state, ObjectModel::from_file(path));
}

void BM_Fr3AllegroTable(benchmark::State& state) {
  const RobotModelPtr robot = load_builtin_robot("fr3_allegro_rh");
  const auto object = load_builtin_object("box");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.7, 0.0, -object->bounding_box().lower.z());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Eigen::VectorXd> configurations;
  for (int c = 0; c < 32; ++c) {
    Eigen::VectorXd q = robot->nominal_q();
    for (int i = 0; i < robot->nq(); ++i) {
      q[i] = std::clamp(q[i] + 0.3 * unit(rng), robot->q_lower()[i], robot->q_upper()[i]);
    }
    configurations.push_back(q);
  }
  run(state, robot, object, X_WO, true, configurations);
}

// Scene construction (once per request): the sphere covers are built here for mesh objects.
void BM_SceneBuildMeshBox(benchmark::State& state) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  const auto object = load_builtin_object("box");
  for (auto _ : state) {
    CollisionScene scene(robot, object, Eigen::Isometry3d::Identity(), CollisionSettings{});
    benchmark::DoNotOptimize(scene.max_cover_bulge());
  }
}

BENCHMARK(BM_AllegroSphere)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AllegroBox)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AllegroMeshBox)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AllegroHammer)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Fr3AllegroTable)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SceneBuildMeshBox)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace frogger

BENCHMARK_MAIN();
