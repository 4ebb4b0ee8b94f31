// EngineCandidateSolver in-process: scene cache hits, misses and LRU order; workspaces reused
// (not rebuilt) in steady state; the stop signal and deadline reach the engine; q conversion
// against an independent rotation oracle; option mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <thread>

#include "engine_candidate_solver.hpp"
#include "engine_result_conversion.hpp"
#include "object/builtin_objects.hpp"
#include "proto_conversions.hpp"
#include "refine/refiner.hpp"
#include "refine/trial_loop.hpp"
#include "robot/builtin_robots.hpp"

namespace frogger::server {
namespace {

class EngineSolver : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_ = load_builtin_robot("allegro_rh");
    sphere_ = load_builtin_object("analytic_sphere");
    box_ = load_builtin_object("analytic_box");
  }

  CandidateJob job(const std::shared_ptr<const ObjectModel>& object, int max_evaluations = 15) const {
    CandidateJob j;
    j.robot = robot_;
    j.object = object;
    auto settings = std::make_shared<RefineSettings>();
    settings->max_evaluations = max_evaluations;
    j.settings = settings;
    const RefineScenePtr scene = RefineScene::create(robot_, object, Eigen::Isometry3d::Identity(),
                                                     to_engine_options(*settings));
    const HeuristicSampler sampler = make_sampler(*scene);
    SamplerWorkspace workspace(*robot_);
    std::mt19937_64 rng(3);
    const InitialGuess guess = sampler.sample(rng, workspace);
    j.configuration.base = guess.base;
    j.configuration.joint_positions = guess.q.tail(robot_->nq() - robot_->num_base_coordinates());
    j.seed = 5;
    return j;
  }

  static inline RobotModelPtr robot_;
  static inline std::shared_ptr<const ObjectModel> sphere_;
  static inline std::shared_ptr<const ObjectModel> box_;
};

TEST_F(EngineSolver, ReusesOneSceneAndOneWorkspaceForSequentialCandidates) {
  EngineCandidateSolver solver;
  const CandidateJob j = job(sphere_);
  StopSignal stop;
  const SolveOutcome first = solver.refine(j, stop);
  ASSERT_TRUE(first.status.ok()) << first.status.error_message();
  for (int i = 0; i < 3; ++i) {
    CandidateJob again = j;
    // Another request with the same values but its own seed (not part of the scene).
    again.settings = std::make_shared<RefineSettings>([&] {
      RefineSettings s = *j.settings;
      s.seed = 100 + static_cast<std::uint64_t>(i);
      return s;
    }());
    const SolveOutcome outcome = solver.refine(again, stop);
    ASSERT_TRUE(outcome.status.ok());
    // Same configuration and job seed: the same q*, however warm the workspace is.
    ASSERT_EQ(outcome.result.q_size(), first.result.q_size());
    for (int k = 0; k < first.result.q_size(); ++k) EXPECT_EQ(outcome.result.q(k), first.result.q(k));
  }
  EXPECT_EQ(solver.scenes().size(), 1u);
  EXPECT_EQ(solver.scenes().misses(), 1u);
  EXPECT_EQ(solver.scenes().hits(), 3u);
}

TEST_F(EngineSolver, SceneCacheEvictsTheLeastRecentlyUsed) {
  SceneCache cache(2);
  const RefineOptions options;
  Eigen::Isometry3d shifted = Eigen::Isometry3d::Identity();
  shifted.translation().x() = 0.01;
  const auto a = cache.get(robot_, sphere_, Eigen::Isometry3d::Identity(), options);
  // Only pools no request holds are evicted (evicting one in use would free nothing): b is
  // watched, not held.
  std::weak_ptr<ScenePool> b = cache.get(robot_, box_, Eigen::Isometry3d::Identity(), options);
  EXPECT_NE(a, b.lock());
  EXPECT_EQ(cache.get(robot_, sphere_, Eigen::Isometry3d::Identity(), options), a);  // a most recent
  const auto c = cache.get(robot_, sphere_, shifted, options);                        // evicts b
  EXPECT_NE(c, a);
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_TRUE(b.expired());
  EXPECT_EQ(cache.get(robot_, sphere_, Eigen::Isometry3d::Identity(), options), a);
  EXPECT_NE(cache.get(robot_, box_, Eigen::Isometry3d::Identity(), options), nullptr);  // rebuilt
  // Pools in use stay past the count until their requests let go: a and c are held.
  EXPECT_EQ(cache.size(), 3u);
  RefineOptions other = options;
  other.friction_coefficient = 0.5;
  EXPECT_NE(scene_key(robot_.get(), sphere_.get(), Eigen::Isometry3d::Identity(), options),
            scene_key(robot_.get(), sphere_.get(), Eigen::Isometry3d::Identity(), other));
}

TEST_F(EngineSolver, PoolHandsOutOneWorkspacePerConcurrentBorrower) {
  ScenePool pool(RefineScene::create(robot_, sphere_, Eigen::Isometry3d::Identity(), RefineOptions{}));
  {
    ScenePool::Lease first = pool.borrow();
    ScenePool::Lease second = pool.borrow();
    EXPECT_NE(&*first, &*second);
    EXPECT_EQ(pool.workspaces_built(), 2u);
  }
  for (int i = 0; i < 5; ++i) ScenePool::Lease lease = pool.borrow();
  EXPECT_EQ(pool.workspaces_built(), 2u);  // steady state: nothing new
}

TEST_F(EngineSolver, StopSignalAndDeadlineReachTheEngine) {
  EngineCandidateSolver solver;
  const CandidateJob j = job(sphere_, 100000);
  StopSignal stopped;
  stopped.request_stop();
  EXPECT_EQ(solver.refine(j, stopped).status.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_EQ(solver.evaluate(j, stopped).status.error_code(), grpc::StatusCode::CANCELLED);

  // A stop raised mid-solve: NLopt's forced stop, the point so far is still validated.
  StopSignal running;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    running.request_stop();
  });
  const auto start = std::chrono::steady_clock::now();
  const SolveOutcome outcome = solver.refine(j, running);
  stopper.join();
  EXPECT_TRUE(outcome.status.ok());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);

  // A deadline becomes the solve's time limit.
  StopSignal soon(StopSignal::Clock::now() + std::chrono::milliseconds(40));
  const auto start2 = std::chrono::steady_clock::now();
  EXPECT_TRUE(solver.refine(j, soon).status.ok());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start2).count(), 5.0);
}

TEST_F(EngineSolver, EvaluateReportsTheEngineCheckAtTheGivenGrasp) {
  EngineCandidateSolver solver;
  const CandidateJob j = job(sphere_);
  StopSignal stop;
  const SolveOutcome refined = solver.refine(j, stop);
  CandidateJob at_result = j;
  v1::Candidate candidate;
  candidate.mutable_q()->mutable_values()->Assign(refined.result.q().begin(), refined.result.q().end());
  at_result.configuration = to_configuration(*robot_, candidate, "c");
  const SolveOutcome evaluated = solver.evaluate(at_result, stop);
  ASSERT_TRUE(evaluated.status.ok());
  EXPECT_EQ(evaluated.result.feasible(), refined.result.feasible());
  EXPECT_NEAR(evaluated.result.normalized_min_weight(), refined.result.normalized_min_weight(), 1e-9);
  EXPECT_EQ(evaluated.result.contacts_size(), static_cast<int>(robot_->fingertips().size()));
  for (int k = 0; k < refined.result.q_size(); ++k) {
    EXPECT_NEAR(evaluated.result.q(k), refined.result.q(k), 1e-12);
  }
}

// The edge margin reaches the engine through the server: a refine on the box with r = 4 mm
// equals frogger::refine() in-process with the same options (violation included; within the
// tolerance when feasible), and the scene (keyed by the options) is not the one without it.
TEST_F(EngineSolver, EdgeMarginRefinesLikeTheEngine) {
  EngineCandidateSolver solver;
  CandidateJob j = job(box_, 300);
  auto settings = std::make_shared<RefineSettings>(*j.settings);
  settings->edge_margin = 0.004;
  j.settings = settings;
  StopSignal stop;
  const SolveOutcome served = solver.refine(j, stop);
  ASSERT_TRUE(served.status.ok()) << served.status.error_message();
  if (served.result.feasible()) {
    EXPECT_LE(served.result.violations().edge_margin(), settings->tolerances.edge_margin);
  }

  const RefineScenePtr scene = RefineScene::create(robot_, box_, Eigen::Isometry3d::Identity(), to_engine_options(*settings));
  RefineWorkspace workspace(scene);
  RefineControls controls;
  controls.seed = j.seed;
  const RefineResult local = frogger::refine(workspace, j.configuration, controls);
  EXPECT_EQ(served.result.feasible(), local.evaluation.feasible);
  EXPECT_EQ(served.result.violations().edge_margin(), local.evaluation.violations.edge_margin);
  EXPECT_EQ(served.result.normalized_min_weight(), local.evaluation.normalized_min_weight);
  EXPECT_EQ(solver.scenes().size(), 1u);
  const SolveOutcome without = solver.refine(job(box_, 300), stop);  // no margin: a scene of its own
  EXPECT_EQ(solver.scenes().size(), 2u);
  EXPECT_EQ(without.result.violations().edge_margin(), 0.0);  // off: not measured
}

TEST(AbsoluteQ, MatchesQuaternionComposition) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot->nq());
    for (int k = 0; k < q.size(); ++k) q[k] = 0.3 * normal(rng);
    const Eigen::Quaterniond q_ref = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::VectorXd out = absolute_q(*robot, q, q_ref.toRotationMatrix());
    // Oracle: quaternion product exp(ω/2) ⊗ q_ref, compared as rotations.
    const Eigen::Vector3d omega = q.segment<3>(3);
    const Eigen::Quaterniond q_chart(Eigen::AngleAxisd(omega.norm(), omega.normalized()));
    const Eigen::Quaterniond expected = q_chart * q_ref;
    const Eigen::Vector3d omega_out = out.segment<3>(3);
    const Eigen::Quaterniond got(Eigen::AngleAxisd(omega_out.norm(), omega_out.normalized()));
    EXPECT_NEAR(std::abs(got.dot(expected)), 1.0, 1e-12);
    EXPECT_LE(omega_out.norm(), M_PI + 1e-12);
    EXPECT_EQ(out.head<3>(), q.head<3>());
    EXPECT_EQ(out.tail(q.size() - 6), q.tail(q.size() - 6));
  }
}

TEST(EngineOptions, MapEveryApiSetting) {
  v1::RefineOptions api;
  api.set_method(v1::METHOD_WU);
  api.set_friction_coefficient(0.5);
  api.set_pyramid_sides(6);
  api.set_max_evaluations(77);
  api.set_solve_time_limit(2.5);
  api.set_table(true);
  api.set_max_solves_per_trial(4);
  api.set_edge_margin(0.004);
  api.mutable_tolerances()->set_edge_margin(2e-3);
  api.set_seed(99);
  const RefineOptions o = to_engine_options(to_refine_settings(api, "options"));
  EXPECT_EQ(o.edge_margin, 0.004);
  EXPECT_EQ(o.tolerances.edge_margin, 2e-3);
  EXPECT_EQ(o.method, frogger::RefineMethod::kWu);
  EXPECT_EQ(o.friction_coefficient, 0.5);
  EXPECT_EQ(o.pyramid_sides, 6);
  EXPECT_EQ(o.max_evaluations, 77);
  EXPECT_EQ(o.solve_time_limit_s, 2.5);
  EXPECT_TRUE(o.table);
  EXPECT_EQ(o.max_solves_per_trial, 4);
  EXPECT_EQ(o.seed, 0u);  // jobs are seeded one by one
  EXPECT_TRUE(std::isinf(to_engine_options(RefineSettings{}).solve_time_limit_s));
  // d_pen passes through unset (the robot's then applies) or as given.
  EXPECT_FALSE(o.fingertip_penetration.has_value());
  api.set_fingertip_penetration(2e-3);
  EXPECT_EQ(to_engine_options(to_refine_settings(api, "options")).fingertip_penetration, std::optional<double>(2e-3));
  EXPECT_EQ(candidate_seed(99, 3), frogger::candidate_seed(99, 3));
}

}  // namespace
}  // namespace frogger::server
