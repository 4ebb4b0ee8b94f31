// No heap allocation per function evaluation in steady state. Links the counting operator new
// (tests/support/counting_allocator.cpp), so it lives in a binary of its own. The collision evaluator (FCL)
// is measured on its own too, so that an allocation inside a dependency is told apart from one
// of ours.

#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "documented_skip.hpp"

#include "counting_allocator.hpp"
#include "refine/grasp_problem.hpp"
#include "refine/refiner.hpp"
#include "refine_test_support.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

struct Counts {
  long problem = 0;
  long collision_only = 0;
};

Counts count_allocations(const std::string& object_name, RefineMethod method, double edge_margin = 0.0) {
  if (!test::counting_allocations()) return {};
  RefineOptions options;
  options.method = method;
  options.edge_margin = edge_margin;
  const RefineScenePtr scene = test::make_scene("allegro_rh", object_name, options);
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(scene->robot());
  std::mt19937_64 rng(21);
  const InitialGuess guess = sampler.sample(rng, sampler_workspace);
  const Eigen::Matrix3d R_ref = guess.base.q_WB.toRotationMatrix();

  // Points along a short random walk, drawn before counting.
  std::normal_distribution<double> step(0.0, 0.002);
  std::vector<Eigen::VectorXd> points(20, guess.q);
  for (size_t k = 1; k < points.size(); ++k) {
    points[k] = points[k - 1];
    for (Eigen::Index j = 0; j < points[k].size(); ++j) points[k][j] += step(rng);
  }

  // Each point and a shifted copy, so consecutive evaluations never hit the cache.
  std::vector<Eigen::VectorXd> shifted;
  for (const auto& q : points) shifted.push_back(q + Eigen::VectorXd::Constant(q.size(), 1e-9));

  GraspProblem problem(scene);
  problem.begin_solve(R_ref, 0);
  for (const auto& q : points) problem.evaluate(q);  // warm-up: buffers reach their sizes
  problem.begin_solve(R_ref, 0);
  for (const auto& q : points) problem.evaluate(q);

  Counts counts;
  long before = test::allocation_count();
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (size_t k = 0; k < points.size(); ++k) {
      problem.evaluate(points[k]);
      problem.evaluate(shifted[k]);
    }
  }
  counts.problem = test::allocation_count() - before;

  // The collision evaluator alone over the same points.
  CollisionEvaluator collision(scene->collision_scene());
  KinematicsData kin(scene->robot());
  kin.R_ref = R_ref;
  Eigen::VectorXd g(collision.num_constraints());
  Eigen::MatrixXd dg_dq(collision.num_constraints(), scene->nq());
  for (size_t k = 0; k < points.size(); ++k) {
    for (const Eigen::VectorXd* q : {&points[k], &shifted[k]}) {
      forward_kinematics(scene->robot(), kin, *q);
      collision.evaluate(kin, g, &dg_dq);
    }
  }
  before = test::allocation_count();
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (size_t k = 0; k < points.size(); ++k) {  // the problem's exact sequence
      for (const Eigen::VectorXd* q : {&points[k], &shifted[k]}) {
        forward_kinematics(scene->robot(), kin, *q);
        collision.evaluate(kin, g, &dg_dq);
      }
    }
  }
  counts.collision_only = test::allocation_count() - before;
  std::printf("[%s %s, edge margin %g] allocations in %d evaluations: problem %ld, collision alone %ld\n",
              object_name.c_str(), to_string(method), edge_margin, 6 * static_cast<int>(points.size()),
              counts.problem, counts.collision_only);
  return counts;
}

TEST(RefineNoAllocation, FroggerEvaluationsOnPrimitive) {
  if (!test::counting_allocations()) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " allocation counting is off under AddressSanitizer";
  const Counts counts = count_allocations("analytic_box", RefineMethod::kFrogger);
  // Everything else (kinematics, SDF, wrench matrix, LP, chain rule) is allocation-free; what
  // remains is inside the collision evaluator (FCL's GJK/EPA), reported by the printout.
  EXPECT_EQ(counts.problem - counts.collision_only, 0);
}

TEST(RefineNoAllocation, FroggerEvaluationsOnMesh) {
  if (!test::counting_allocations()) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " allocation counting is off under AddressSanitizer";
  const Counts counts = count_allocations("box", RefineMethod::kFrogger);
  EXPECT_EQ(counts.problem - counts.collision_only, 0);
}

TEST(RefineNoAllocation, EdgeMarginEvaluations) {
  if (!test::counting_allocations()) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " allocation counting is off under AddressSanitizer";
  for (const char* object : {"analytic_box", "box"}) {
    const Counts counts = count_allocations(object, RefineMethod::kFrogger, 0.004);
    EXPECT_EQ(counts.problem - counts.collision_only, 0) << object;
  }
  const Counts wu = count_allocations("box", RefineMethod::kWu, 0.004);
  EXPECT_EQ(wu.problem - wu.collision_only, 0);
}

TEST(RefineNoAllocation, WuEvaluations) {
  if (!test::counting_allocations()) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " allocation counting is off under AddressSanitizer";
  const Counts counts = count_allocations("analytic_sphere", RefineMethod::kWu);
  EXPECT_EQ(counts.problem - counts.collision_only, 0);
}

TEST(RefineNoAllocation, ReportsWholeSolve) {
  if (!test::counting_allocations()) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " allocation counting is off under AddressSanitizer";
  const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_sphere");
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(scene->robot());
  std::mt19937_64 rng(8);
  const InitialGuess guess = sampler.sample(rng, sampler_workspace);
  RefineWorkspace workspace(scene);
  refine(workspace, guess.q, guess.base.q_WB.toRotationMatrix());
  const long before = test::allocation_count();
  const RefineResult result = refine(workspace, guess.q, guess.base.q_WB.toRotationMatrix());
  const long per_solve = test::allocation_count() - before;
  std::printf("[whole solve] %ld allocations for %d evaluations (NLopt's SLSQP work arrays, "
              "validation with qhull and exact collision distances)\n",
              per_solve, result.evaluations);
  RecordProperty("allocations_per_solve", std::to_string(per_solve));
}

}  // namespace
}  // namespace frogger
