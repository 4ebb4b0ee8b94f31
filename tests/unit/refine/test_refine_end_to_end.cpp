// End to end: the trial loop (heuristic sampler + SLSQP) on allegro_rh around a sphere, a box, a
// cylinder, a watertight mesh and an open (raw) mesh; the Wu baseline; the Barrett hand's
// coupled joints; the arm on the table. Every grasp the refiner calls feasible must pass the
// independent check of independent_grasp_check.hpp (URDF limits and mimic couplings by urdfdom,
// poses by KDL, hand-written SDFs and brute-force mesh oracles, the wrench matrix and LPs on
// GLPK, collisions on FCL). The new cases run a few trials each.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "independent_grasp_check.hpp"
#include "object/builtin_objects.hpp"
#include "object/object_model.hpp"
#include "refine/refiner.hpp"
#include "refine_test_support.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream stream(path);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

const test::IndependentRobot& oracle_for(const RobotModel& robot) {
  static std::map<std::string, std::unique_ptr<test::IndependentRobot>> oracles;
  auto& slot = oracles[robot.name()];
  if (!slot) {
    const std::filesystem::path urdf =
        std::filesystem::path(assets_directory()) / "robots" / robot.name() / (robot.name() + ".urdf");
    slot = std::make_unique<test::IndependentRobot>(robot, read_text(urdf));
  }
  return *slot;
}

// Runs `trials` trials of the trial loop; every grasp the refiner calls feasible must pass the
// independent check, and at least `min_converged` of them must converge.
// `truth`: see independent_check (the solid a defective scene object stands for).
void run_case(const RefineScenePtr& scene, const std::string& label, int trials, int min_converged,
              const ObjectModel* truth = nullptr) {
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  RefineWorkspace workspace(scene);
  SamplerWorkspace sampler_workspace(scene->robot());
  const test::IndependentRobot& oracle = oracle_for(scene->robot());
  int converged = 0;
  std::vector<double> solve_times;
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(trials); ++seed) {
    const TrialResult trial =
        run_trial(workspace, sampler, sampler_workspace, candidate_seed(1234, seed));
    solve_times.insert(solve_times.end(), trial.solve_times_s.begin(), trial.solve_times_s.end());
    if (!trial.feasible) continue;
    ++converged;
    EXPECT_EQ(test::independent_check(*scene, trial.result, oracle, truth), "")
        << label << " seed " << seed << " failed the independent check";
    if (scene->options().method == RefineMethod::kFrogger) {
      EXPECT_GE(trial.result.evaluation.normalized_min_weight, scene->options().min_normalized_min_weight - 1e-5);
    }
    EXPECT_NEAR(trial.result.base.q_WB.norm(), 1.0, 1e-12);
  }
  EXPECT_GE(converged, min_converged) << label << ": " << converged << " of " << trials << " trials converged";
  std::sort(solve_times.begin(), solve_times.end());
  if (!solve_times.empty()) {
    ::testing::Test::RecordProperty(label + "_median_solve_ms", std::to_string(1e3 * solve_times[solve_times.size() / 2]));
  }
}

RefineOptions trial_options() {
  RefineOptions options;
  options.trial_time_limit_s = 20.0;
  options.max_solves_per_trial = 30;
  return options;
}

void run_object(const std::string& object_name) {
  run_case(test::make_scene("allegro_rh", object_name, trial_options()), object_name, 10, 9);
}

TEST(RefineEndToEnd, AllegroOnSphere) { run_object("analytic_sphere"); }
TEST(RefineEndToEnd, AllegroOnBox) { run_object("analytic_box"); }
TEST(RefineEndToEnd, AllegroOnCylinder) { run_object("analytic_cylinder"); }

TEST(RefineEndToEnd, AllegroOnWatertightMesh) {
  const auto object = load_builtin_object("cylinder");  // the tessellated cylinder
  ASSERT_TRUE(object->report().watertight);
  run_case(RefineScene::create(test::robot_named("allegro_rh"), object, Eigen::Isometry3d::Identity(), trial_options()),
           "mesh_cylinder", 3, 1);
}

TEST(RefineEndToEnd, AllegroOnRawMeshWithAHole) {
  // A raw scan's defect: the cylinder mesh with a hole in its bottom cap (the cap's triangles
  // within 12 mm of the axis removed): not watertight, its sign from the winding number.
  const auto closed = load_builtin_object("cylinder");
  TriangleMesh open = closed->mesh();
  const double bottom = closed->bounding_box().lower.z();
  std::vector<Eigen::Vector3i> kept;
  for (const Eigen::Vector3i& f : open.faces) {
    const Eigen::Vector3d centroid = (open.vertices[f[0]] + open.vertices[f[1]] + open.vertices[f[2]]) / 3.0;
    const bool hole = centroid.z() < bottom + 1e-9 && centroid.head<2>().norm() < 0.012;
    if (!hole) kept.push_back(f);
  }
  ASSERT_LT(kept.size(), open.faces.size());
  open.faces = kept;
  const auto object = ObjectModel::from_mesh(open, "open_cylinder");
  ASSERT_FALSE(object->report().watertight);
  // Judged against the closed cylinder the scan stands for: across the hole the open mesh's
  // sign jumps (points just inside the opening are ~6 mm from any triangle), so a fingertip
  // sphere over the hole has no well-defined depth in the open mesh; in the true solid it has.
  run_case(RefineScene::create(test::robot_named("allegro_rh"), object, Eigen::Isometry3d::Identity(), trial_options()),
           "open_cylinder", 3, 1, closed.get());
}

// A mesh whose centre of mass is 38 mm from O (the tessellated cylinder moved in its file, put
// back at the world origin by X_WO): the independent check recomputes the torque reference (its
// own tetrahedron sum) and the metric about it, and about the origin.
TEST(RefineEndToEnd, AllegroOnOffsetMeshAboutTheCenterOfMassAndTheOrigin) {
  const Eigen::Vector3d d(0.02, -0.01, 0.03);
  TriangleMesh mesh = builtin_object_mesh("cylinder");
  for (Eigen::Vector3d& v : mesh.vertices) v += d;
  const auto object = ObjectModel::from_mesh(mesh, "offset_cylinder");
  ASSERT_TRUE(object->report().watertight);
  ASSERT_GT(object->mass_properties().center_of_mass.norm(), 0.035);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = -d;
  for (const TorqueReference reference : {TorqueReference::kCenterOfMass, TorqueReference::kObjectOrigin}) {
    RefineOptions options = trial_options();
    options.torque_reference = reference;
    run_case(RefineScene::create(test::robot_named("allegro_rh"), object, X_WO, options),
             std::string("offset_cylinder_") + to_string(reference), 3, 1);
  }
}

TEST(RefineEndToEnd, WuMethodOnBox) {
  RefineOptions options = trial_options();
  options.method = RefineMethod::kWu;
  // Pinned to the paper's d_pen (allegro_rh's own is 1 mm): these three seeds pass the bar at
  // 3 mm and converge 0 of 3 at 1 mm. Not a loss of the baseline's: over 10 seeds Wu converges
  // 4 / 1 of 10 on this box and 0 / 4 of 10 on the mesh box at 3 / 1 mm; the test is of Wu's
  // constraints, not of d_pen.
  options.fingertip_penetration = 3e-3;
  run_case(test::make_scene("allegro_rh", "analytic_box", options), "wu_box", 3, 1);
}

TEST(RefineEndToEnd, BarrettCouplingsOnCylinder) {
  run_case(test::make_scene("barrett_bh280", "analytic_cylinder", trial_options()), "barrett_cylinder", 3, 1);
}

TEST(RefineEndToEnd, ArmOnTheTable) {
  RefineOptions options = trial_options();
  options.table = true;
  run_case(test::make_scene("fr3_allegro_rh", "analytic_box", options), "arm_table_box", 3, 1);
}

TEST(RefineEndToEnd, ResultIsConsistentWithItsCheck) {
  const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_sphere");
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(scene->robot());
  std::mt19937_64 rng(5);
  const InitialGuess guess = sampler.sample(rng, sampler_workspace);
  RefineWorkspace workspace(scene);
  const RefineResult result = refine(workspace, guess.q, guess.base.q_WB.toRotationMatrix());
  EXPECT_GT(result.evaluations, 0);
  EXPECT_GT(result.point_evaluations, 0);
  EXPECT_FALSE(result.nlopt_status_name.empty());
  // The re-validation is reproducible.
  const GraspEvaluation again = workspace.validator().evaluate(result.q, result.R_ref);
  EXPECT_EQ(again.feasible, result.feasible());
  EXPECT_EQ(again.violations.surface, result.evaluation.violations.surface);
  EXPECT_EQ(again.normalized_min_weight, result.evaluation.normalized_min_weight);
  // The base pose agrees with q in its chart.
  KinematicsData kin(scene->robot());
  kin.R_ref = result.R_ref;
  forward_kinematics(scene->robot(), kin, result.q);
  EXPECT_TRUE(kin.R_WB.isApprox(result.base.q_WB.toRotationMatrix(), 1e-9));
  EXPECT_TRUE(kin.p_WB.isApprox(result.base.p_WB, 1e-12));
}

}  // namespace
}  // namespace frogger
