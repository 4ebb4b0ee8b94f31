// The assembled problem's derivatives (objective, equality and inequality Jacobians) against
// central finite differences, at perturbed sampler guesses (fingertips a few cm from the
// object, collision pairs active). Coordinates where the forward and backward differences
// disagree sit on a kink (LP basis change, SDF medial axis, witness switch) and are skipped.

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "refine/grasp_problem.hpp"
#include "refine_test_support.hpp"

namespace frogger {
namespace {

struct FdTally {
  int checked = 0;
  int skipped = 0;
};

// Evaluates row `row` of a block ('f', 'h' or 'c') of the problem at q.
double block_value(GraspProblem& problem, char block, int row, const Eigen::VectorXd& q) {
  problem.evaluate(q);
  if (block == 'f') return problem.objective();
  if (block == 'h') return problem.equality_values()[row];
  return problem.inequality_values()[row];
}

Eigen::RowVectorXd block_gradient(GraspProblem& problem, char block, int row) {
  if (block == 'f') return problem.objective_gradient().transpose();
  if (block == 'h') return problem.equality_jacobian().row(row);
  return problem.inequality_jacobian().row(row);
}

void check_row(GraspProblem& problem, char block, int row, const Eigen::VectorXd& q,
               const std::string& label, FdTally& tally) {
  constexpr double kStep = 1e-6;
  problem.evaluate(q);
  const Eigen::RowVectorXd analytic = block_gradient(problem, block, row);
  const double f0 = block_value(problem, block, row, q);
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    Eigen::VectorXd q_plus = q, q_minus = q;
    q_plus[j] += kStep;
    q_minus[j] -= kStep;
    const double f_plus = block_value(problem, block, row, q_plus);
    const double f_minus = block_value(problem, block, row, q_minus);
    const double forward = (f_plus - f0) / kStep;
    const double backward = (f0 - f_minus) / kStep;
    const double central = (f_plus - f_minus) / (2.0 * kStep);
    const double scale = std::max(1.0, std::abs(central));
    if (std::abs(forward - backward) > 1e-3 * scale) {
      ++tally.skipped;
      continue;
    }
    ++tally.checked;
    EXPECT_NEAR(analytic[j], central, 2e-4 * scale)
        << label << " block " << block << " row " << row << " coordinate " << j << " ("
        << problem.scene().robot().coordinate_names()[static_cast<size_t>(j)] << ")";
  }
}

void check_problem(const RefineScenePtr& scene, int num_configurations, std::uint64_t seed,
                   const std::string& label) {
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  SamplerWorkspace sampler_workspace(scene->robot());
  GraspProblem problem(scene);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  FdTally tally;
  int active_pairs = 0;
  for (int c = 0; c < num_configurations; ++c) {
    const InitialGuess guess = sampler.sample(rng, sampler_workspace);
    Eigen::VectorXd q = guess.q;
    const int first_joint = scene->robot().num_base_coordinates();
    for (Eigen::Index j = first_joint; j < q.size(); ++j) q[j] += noise(rng);
    q = q.cwiseMax(scene->robot().q_lower()).cwiseMin(scene->robot().q_upper());
    problem.begin_solve(guess.base.q_WB.toRotationMatrix(), 0);
    problem.evaluate(q);
    const std::string where = label + " configuration " + std::to_string(c);
    if (problem.min_weight_row() >= 0) check_row(problem, 'f', 0, q, where, tally);
    for (int r = 0; r < problem.num_equalities(); ++r) check_row(problem, 'h', r, q, where, tally);
    problem.evaluate(q);
    for (int r = 0; r < problem.num_inequalities(); ++r) {
      problem.evaluate(q);
      const bool inactive_collision =
          r >= problem.collision_row() && problem.inequality_jacobian().row(r).isZero(0.0);
      if (inactive_collision) continue;  // constant: nothing to differentiate
      if (r >= problem.collision_row()) ++active_pairs;
      check_row(problem, 'c', r, q, where, tally);
    }
  }
  EXPECT_GT(active_pairs, 0) << label << ": no collision pair was active";
  EXPECT_GT(tally.checked, 4 * tally.skipped) << label << ": too many kinks skipped";
  ::testing::Test::RecordProperty(label + "_checked", tally.checked);
  ::testing::Test::RecordProperty(label + "_skipped", tally.skipped);
}

TEST(GraspProblemGradients, FroggerAllegroNearSphere) {
  check_problem(test::make_scene("allegro_rh", "analytic_sphere"), 2, 11, "allegro_sphere");
}

TEST(GraspProblemGradients, FroggerAllegroNearBox) {
  check_problem(test::make_scene("allegro_rh", "analytic_box"), 2, 12, "allegro_box");
}

TEST(GraspProblemGradients, WuAllegroNearSphere) {
  RefineOptions options;
  options.method = RefineMethod::kWu;
  check_problem(test::make_scene("allegro_rh", "analytic_sphere", options), 2, 13, "wu_sphere");
}

TEST(GraspProblemGradients, FroggerArmOnTable) {
  RefineOptions options;
  options.table = true;
  check_problem(test::make_scene("fr3_allegro_rh", "analytic_box", options), 2, 14, "arm_table");
}

TEST(GraspProblemGradients, CacheServesRepeatedPoints) {
  const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_sphere");
  GraspProblem problem(scene);
  problem.begin_solve(Eigen::Matrix3d::Identity(), 0);
  Eigen::VectorXd q = scene->robot().nominal_q();
  q[0] = 0.1;
  problem.evaluate(q);
  problem.evaluate(q);
  EXPECT_EQ(problem.num_point_evaluations(), 1);
  q[0] += 1e-12;
  problem.evaluate(q);
  EXPECT_EQ(problem.num_point_evaluations(), 2);
}

}  // namespace
}  // namespace frogger
