// The assembled problem's derivatives (objective, equality and inequality Jacobians, every row
// including the all-zero ones) against central finite differences with the differences' own
// error estimate, at perturbed sampler guesses (fingertips a few cm from the object, collision
// pairs active). Coordinates where the forward and backward differences disagree sit on a kink
// (LP basis change, SDF medial axis, witness switch) and are skipped.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "collision/collision_scene.hpp"
#include "refine/grasp_problem.hpp"
#include "refine_test_support.hpp"

namespace frogger {
namespace {

struct FdTally {
  int checked = 0;
  int skipped = 0;
  int zero_rows_checked = 0;
  double worst_ratio = 0.0;  // max |analytic − fd| / tolerance over the checked entries
};

// Every value of the problem at q: objective (if any), equalities, inequalities, stacked.
Eigen::VectorXd all_values(GraspProblem& problem, const Eigen::VectorXd& q) {
  problem.evaluate(q);
  const bool has_objective = problem.min_weight_row() >= 0;
  Eigen::VectorXd v(static_cast<Eigen::Index>(has_objective) + problem.num_equalities() + problem.num_inequalities());
  Eigen::Index at = 0;
  if (has_objective) v[at++] = problem.objective();
  v.segment(at, problem.num_equalities()) = problem.equality_values();
  at += problem.num_equalities();
  v.segment(at, problem.num_inequalities()) = problem.inequality_values();
  return v;
}

// The matching stacked Jacobian.
Eigen::MatrixXd all_gradients(GraspProblem& problem, const Eigen::VectorXd& q) {
  problem.evaluate(q);
  const bool has_objective = problem.min_weight_row() >= 0;
  Eigen::MatrixXd J(static_cast<Eigen::Index>(has_objective) + problem.num_equalities() + problem.num_inequalities(), q.size());
  Eigen::Index at = 0;
  if (has_objective) J.row(at++) = problem.objective_gradient().transpose();
  J.middleRows(at, problem.num_equalities()) = problem.equality_jacobian();
  at += problem.num_equalities();
  J.middleRows(at, problem.num_inequalities()) = problem.inequality_jacobian();
  return J;
}

// Floor of the tolerance of a collision row: self pairs with a box, cylinder or convex-mesh
// shape go through FCL's GJK, whose witness points (hence gradients) are accurate to ~1e-6 m
// (measured errors up to 6e-6 on the arm's box/cylinder links); sphere and capsule pairs,
// object and table pairs are exact.
double collision_floor(const RefineScene& scene, int pair) {
  const CollisionPair& p = scene.collision_scene()->pairs()[static_cast<size_t>(pair)];
  if (p.kind != PairKind::kSelf) return 1e-8;
  for (const int link : {p.link_a, p.link_b}) {
    for (const CollisionShape& shape : scene.robot().links()[static_cast<size_t>(link)].collision_shapes) {
      if (shape.type != ShapeType::kSphere && shape.type != ShapeType::kCapsule) return 1e-5;
    }
  }
  return 1e-8;
}

std::string pair_label(const RefineScene& scene, int pair) {
  const CollisionPair& p = scene.collision_scene()->pairs()[static_cast<size_t>(pair)];
  std::string label = std::string(to_string(p.kind)) + " " + scene.robot().links()[static_cast<size_t>(p.link_a)].name;
  if (p.link_b >= 0) label += "/" + scene.robot().links()[static_cast<size_t>(p.link_b)].name;
  for (const int link : {p.link_a, p.link_b}) {
    if (link < 0) continue;
    for (const CollisionShape& shape : scene.robot().links()[static_cast<size_t>(link)].collision_shapes) {
      label += " " + std::to_string(static_cast<int>(shape.type));
    }
  }
  return label;
}

// Every row, zero rows included (a bug that zeroes an active pair's gradient must show), against
// central differences with the differences' own error estimate: the step-h and step-2h central
// differences differ by 3/4 of the truncation error of the coarser one, so
//     tolerance = 10 (|D(h) − D(2h)| + 4 ε max|f| / h) + 1e-6 |D(h)| + floor,
// with h = 1e-6 or 1e-4, whichever estimates the smaller error (the larger step averages out
// GJK's ~1e-10 noise in the distances), floor 1e-8 (collision rows: collision_floor()).
// Coordinates where the step-1e-6 forward and backward differences disagree by more than 1e-3
// sit on a kink (LP basis change, SDF medial axis, witness switch): skipped.
void check_problem_at(GraspProblem& problem, const Eigen::VectorXd& q, const std::string& where,
                      FdTally& tally) {
  const Eigen::VectorXd f0 = all_values(problem, q);
  const Eigen::MatrixXd analytic = all_gradients(problem, q);
  const int first_collision_row = static_cast<int>(f0.size()) - problem.num_inequalities() + problem.collision_row();
  std::vector<bool> zero_row(static_cast<size_t>(f0.size()));
  for (Eigen::Index r = 0; r < f0.size(); ++r) zero_row[static_cast<size_t>(r)] = analytic.row(r).isZero(0.0);
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    Eigen::VectorXd q_shift = q;
    const auto at = [&](double step) {
      q_shift[j] = q[j] + step;
      return all_values(problem, q_shift);
    };
    struct Differences {
      double h;
      Eigen::VectorXd plus, minus, plus2, minus2;
    };
    std::vector<Differences> steps;
    for (const double h : {1e-6, 1e-4}) steps.push_back({h, at(h), at(-h), at(2 * h), at(-2 * h)});
    for (Eigen::Index r = 0; r < f0.size(); ++r) {
      const Differences& fine = steps[0];
      const double forward = (fine.plus[r] - f0[r]) / fine.h;
      const double backward = (f0[r] - fine.minus[r]) / fine.h;
      if (std::abs(forward - backward) > 1e-3 * std::max(1.0, std::abs(0.5 * (forward + backward)))) {
        ++tally.skipped;
        continue;
      }
      double central = 0.0, error = std::numeric_limits<double>::infinity();
      for (const Differences& d : steps) {
        const double c1 = (d.plus[r] - d.minus[r]) / (2.0 * d.h);
        const double c2 = (d.plus2[r] - d.minus2[r]) / (4.0 * d.h);
        const double magnitude = std::max({std::abs(f0[r]), std::abs(d.plus2[r]), std::abs(d.minus2[r])});
        const double e = std::abs(c1 - c2) + 4.0 * std::numeric_limits<double>::epsilon() * magnitude / d.h;
        if (e < error) {
          error = e;
          central = c1;
        }
      }
      const bool collision = r >= first_collision_row;
      const double floor = collision ? collision_floor(problem.scene(), problem.collision_row_pairs()[static_cast<size_t>(r - first_collision_row)]) : 1e-8;
      const double tolerance = 10.0 * error + 1e-6 * std::abs(central) + floor;
      ++tally.checked;
      if (zero_row[static_cast<size_t>(r)] && collision) ++tally.zero_rows_checked;
      tally.worst_ratio = std::max(tally.worst_ratio, std::abs(analytic(r, j) - central) / tolerance);
      EXPECT_NEAR(analytic(r, j), central, tolerance)
          << where << " row " << r << (collision ? " (collision pair " + pair_label(problem.scene(), problem.collision_row_pairs()[static_cast<size_t>(r - first_collision_row)]) + ")" : "")
          << " coordinate " << j << " ("
          << problem.scene().robot().coordinate_names()[static_cast<size_t>(j)] << ")";
    }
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
  ASSERT_EQ(problem.num_inequalities() - problem.collision_row(),
            static_cast<int>(scene->collision_scene()->solver_pairs().size()));
  for (int c = 0; c < num_configurations; ++c) {
    const InitialGuess guess = sampler.sample(rng, sampler_workspace);
    Eigen::VectorXd q = guess.q;
    const int first_joint = scene->robot().num_base_coordinates();
    for (Eigen::Index j = first_joint; j < q.size(); ++j) q[j] += noise(rng);
    q = q.cwiseMax(scene->robot().q_lower()).cwiseMin(scene->robot().q_upper());
    problem.begin_solve(guess.base.q_WB.toRotationMatrix(), 0);
    problem.evaluate(q);
    for (int r = problem.collision_row(); r < problem.num_inequalities(); ++r) {
      active_pairs += problem.inequality_jacobian().row(r).isZero(0.0) ? 0 : 1;
    }
    check_problem_at(problem, q, label + " configuration " + std::to_string(c), tally);
  }
  EXPECT_GT(active_pairs, 0) << label << ": no collision pair was active";
  EXPECT_GT(tally.zero_rows_checked, 0) << label << ": no inactive collision row was compared";
  EXPECT_GT(tally.checked, 4 * tally.skipped) << label << ": too many kinks skipped";
  ::testing::Test::RecordProperty(label + "_checked", tally.checked);
  ::testing::Test::RecordProperty(label + "_skipped", tally.skipped);
  std::printf("%s: %d entries checked (%d in zero collision rows), %d skipped at kinks, worst error %.3f of its tolerance\n",
              label.c_str(), tally.checked, tally.zero_rows_checked, tally.skipped, tally.worst_ratio);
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

// Torques about a reference point away from O: the builtin cone mesh (centred at half height,
// its centre of mass 22.5 mm below O), about its centre of mass (the default) and about O.
TEST(GraspProblemGradients, FroggerAllegroNearConeAboutItsCenterOfMass) {
  const RefineScenePtr scene = test::make_scene("allegro_rh", "cone");
  ASSERT_EQ(scene->options().torque_reference, TorqueReference::kCenterOfMass);
  ASSERT_GT(scene->p_OR().norm(), 0.02);
  check_problem(scene, 2, 15, "cone_com");
}

TEST(GraspProblemGradients, FroggerAllegroNearConeAboutItsOrigin) {
  RefineOptions options;
  options.torque_reference = TorqueReference::kObjectOrigin;
  const RefineScenePtr scene = test::make_scene("allegro_rh", "cone", options);
  ASSERT_EQ(scene->p_OR(), Eigen::Vector3d::Zero());
  check_problem(scene, 2, 15, "cone_origin");
}

TEST(GraspProblemGradients, WuAllegroNearConeAboutItsCenterOfMass) {
  RefineOptions options;
  options.method = RefineMethod::kWu;
  check_problem(test::make_scene("allegro_rh", "cone", options), 2, 16, "wu_cone_com");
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
