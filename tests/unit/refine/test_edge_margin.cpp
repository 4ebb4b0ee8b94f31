// The edge-margin constraint r + s(p_i + r n_i) ≤ 0 (engine/refine/edge_margin.hpp):
// its value on known geometry (box edges and face centres, the l_bracket's concave corner),
// its rows' Jacobian against central differences on an analytic and a mesh box (contacts moved
// 1 mm from an edge, where the rows are active, and where they are not), the row layout, and
// refinement with r = 4 mm checked against the distance to the object's edges computed here.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "object/builtin_objects.hpp"
#include "refine/edge_margin.hpp"
#include "refine/grasp_problem.hpp"
#include "refine/refiner.hpp"
#include "refine_test_support.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

constexpr double kMargin = 0.004;  // r (m)

// The ball's inward normal at p_OC as the refiner computes it (the exact gradient).
Eigen::Vector3d inward_normal(const ObjectModel& object, const Eigen::Vector3d& p_OC) {
  SdfResult sdf;
  object.query(p_OC, SdfQueryOptions{}, sdf);
  return edge_ball_normal(sdf);
}

double margin_at(const ObjectModel& object, const Eigen::Vector3d& p_OC, double r = kMargin) {
  return edge_margin_value(object, p_OC, inward_normal(object, p_OC), r);
}

TEST(EdgeMarginGeometry, AnalyticBoxEdgeAndFaceCentre) {
  const auto box = load_builtin_object("analytic_box");  // 60 x 50 x 90 mm
  const double top = 0.045;
  // 1 mm from the edge x = 30 mm of the top face: the ball's centre is 1 mm from the side face.
  EXPECT_NEAR(margin_at(*box, Eigen::Vector3d(0.029, 0.0, top)), kMargin - 0.001, 1e-12);
  EXPECT_GT(margin_at(*box, Eigen::Vector3d(0.029, 0.0, top)), 0.0);
  // Near a corner both side faces are closer than r: the nearer one decides.
  EXPECT_NEAR(margin_at(*box, Eigen::Vector3d(0.029, 0.0235, top)), kMargin - 0.001, 1e-12);
  EXPECT_NEAR(margin_at(*box, Eigen::Vector3d(0.0, 0.0, top)), 0.0, 1e-12);
  // Exactly r from the edge: the ball touches the side face, g = 0 again.
  EXPECT_NEAR(margin_at(*box, Eigen::Vector3d(0.030 - kMargin, 0.0, top)), 0.0, 1e-12);
}

TEST(EdgeMarginGeometry, MeshBoxEdgeAndFaceCentre) {
  const auto box = load_builtin_object("box");
  const double tol = RefineTolerances{}.edge_margin;
  const double top = box->bounding_box().upper.z();
  const double side = box->bounding_box().upper.x();
  EXPECT_GT(margin_at(*box, Eigen::Vector3d(side - 0.001, 0.0, top)), tol);
  EXPECT_NEAR(margin_at(*box, Eigen::Vector3d(0.0, 0.0, top)), 0.0, 1e-9);
}

TEST(EdgeMarginGeometry, LBracketConcaveCornerIsAllowed) {
  // Horizontal leg z in [lower, lower + t], vertical leg x in [lower, lower + t]: the concave
  // edge runs along y at x = z = lower + t. Points on the horizontal leg's top face next to it.
  const auto bracket = load_builtin_object("l_bracket");
  const double tol = RefineTolerances{}.edge_margin;
  const Eigen::Vector3d lower = bracket->bounding_box().lower;
  const double t = 0.012;
  for (double offset : {0.001, 0.002, 0.003, 0.006}) {
    const Eigen::Vector3d p_OC(lower.x() + t + offset, 0.0, lower.z() + t);
    ASSERT_NEAR(bracket->signed_distance(p_OC), 0.0, 1e-9);
    EXPECT_LE(margin_at(*bracket, p_OC), tol) << "offset " << offset;
  }
  // The same distance from the convex outer edge of that leg is rejected.
  const Eigen::Vector3d p_convex(bracket->bounding_box().upper.x() - 0.001, 0.0, lower.z() + t);
  EXPECT_GT(margin_at(*bracket, p_convex), tol);
}

TEST(EdgeMarginRows, LayoutForBothMethods) {
  RefineOptions options;
  options.edge_margin = kMargin;
  for (RefineMethod method : {RefineMethod::kFrogger, RefineMethod::kWu}) {
    options.method = method;
    const RefineScenePtr scene = test::make_scene("allegro_rh", "analytic_box", options);
    const GraspProblem with(scene);
    RefineOptions off = options;
    off.edge_margin = 0.0;
    const GraspProblem without(test::make_scene("allegro_rh", "analytic_box", off));
    const int nc = with.num_contacts();
    const int first = method == RefineMethod::kFrogger ? 1 : 0;
    EXPECT_EQ(with.edge_margin_row(), first);
    EXPECT_EQ(with.collision_row(), first + nc);
    EXPECT_EQ(with.num_inequalities(), without.num_inequalities() + nc);
    EXPECT_EQ(without.edge_margin_row(), -1);
    EXPECT_EQ(without.collision_row(), first);
  }
}

// The fixtures' options are pinned rather than taken from the refiner's or the hand's
// defaults, so that the grasp the rows are differentiated at (whose contacts must reach the
// box's edges and leave rows active and inactive) does not move when a default does: the
// paper's μ, l̄ and d_pen = 3 mm, with which seed 31 gives such a grasp on both boxes.
RefineOptions pinned_options() {
  RefineOptions options;
  options.friction_coefficient = 0.7;
  options.min_normalized_min_weight = 0.3;
  options.min_distance = 1e-3;
  options.fingertip_penetration = 3e-3;
  return options;
}

// A feasible grasp (no margin) of `object_name`, to start from contacts on the surface.
RefineResult grasp_on(const std::string& object_name, std::uint64_t seed) {
  RefineOptions options = pinned_options();
  options.max_solves_per_trial = 20;
  options.trial_time_limit_s = 30.0;
  const RefineScenePtr scene = test::make_scene("allegro_rh", object_name, options);
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  RefineWorkspace workspace(scene);
  SamplerWorkspace sampler_workspace(scene->robot());
  return run_trial(workspace, sampler, sampler_workspace, candidate_seed(seed, 0)).result;
}

// q shifted (base translation; X_WO is the identity) so that contact i lies 1 mm from the
// edge of its face nearest to it, on a box of half sizes `half`.
Eigen::VectorXd near_edge(const Eigen::VectorXd& q, const Eigen::Vector3d& p_OC, const Eigen::Vector3d& half) {
  const Eigen::Vector3d u = p_OC.cwiseAbs().cwiseQuotient(half);
  int face = 0;
  u.maxCoeff(&face);
  int edge = (face + 1) % 3;
  if (u[(face + 2) % 3] > u[edge]) edge = (face + 2) % 3;
  const double sign = p_OC[edge] >= 0.0 ? 1.0 : -1.0;
  Eigen::VectorXd shifted = q;
  shifted[edge] += sign * (half[edge] - 0.001) - p_OC[edge];
  return shifted;
}

struct FdTally {
  int checked = 0;
  int skipped = 0;
  int active = 0;    // rows whose ball centre is nearer another face than the contact's own
  int inactive = 0;
};

void check_edge_rows(GraspProblem& problem, const Eigen::VectorXd& q, const std::string& label, FdTally& tally) {
  constexpr double kStep = 1e-6;
  const ObjectModel& object = problem.scene().object();
  const int first = problem.edge_margin_row();
  ASSERT_GE(first, 0);
  problem.evaluate(q);
  const Eigen::VectorXd g0 = problem.inequality_values();
  const GraspProblem::RowMajorMatrix analytic = problem.inequality_jacobian();
  for (int i = 0; i < problem.num_contacts(); ++i) {
    const Eigen::Vector3d p = problem.contact_points_O().col(i);
    const Eigen::Vector3d n = inward_normal(object, p);
    SdfResult ball;
    object.query(edge_ball_centre(p, n, kMargin), SdfQueryOptions{}, ball);
    (ball.gradient.dot(n) > -1.0 + 1e-6 ? tally.active : tally.inactive) += 1;
  }
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    Eigen::VectorXd q_plus = q, q_minus = q;
    q_plus[j] += kStep;
    q_minus[j] -= kStep;
    problem.evaluate(q_plus);
    const Eigen::VectorXd g_plus = problem.inequality_values();
    problem.evaluate(q_minus);
    const Eigen::VectorXd g_minus = problem.inequality_values();
    for (int i = 0; i < problem.num_contacts(); ++i) {
      const int row = first + i;
      const double forward = (g_plus[row] - g0[row]) / kStep;
      const double backward = (g0[row] - g_minus[row]) / kStep;
      const double central = (g_plus[row] - g_minus[row]) / (2.0 * kStep);
      const double scale = std::max(1.0, std::abs(central));
      if (std::abs(forward - backward) > 1e-3 * scale) {  // a kink (medial axis, feature switch)
        ++tally.skipped;
        continue;
      }
      ++tally.checked;
      EXPECT_NEAR(analytic(row, j), central, 2e-5 * scale)
          << label << " contact " << i << " coordinate " << j << " ("
          << problem.scene().robot().coordinate_names()[static_cast<size_t>(j)] << ")";
    }
  }
}

void check_gradients(const std::string& object_name, RefineMethod method) {
  const RefineResult start = grasp_on(object_name, 31);
  ASSERT_TRUE(start.feasible()) << object_name << ": the fixture found no grasp to start from";
  RefineOptions options = pinned_options();
  options.method = method;
  options.edge_margin = kMargin;
  const RefineScenePtr scene = test::make_scene("allegro_rh", object_name, options);
  const AxisAlignedBox& aabb = scene->object().bounding_box();
  const Eigen::Vector3d half = 0.5 * (aabb.upper - aabb.lower);
  GraspProblem problem(scene);
  problem.begin_solve(start.R_ref, 0);
  FdTally tally;
  check_edge_rows(problem, start.q, object_name + " at q*", tally);
  for (int i = 0; i < problem.num_contacts(); ++i) {
    const Eigen::VectorXd q = near_edge(start.q, start.evaluation.contact_points_O.col(i), half);
    problem.evaluate(q);
    EXPECT_GT(problem.inequality_values()[problem.edge_margin_row() + i], 0.5 * kMargin)
        << object_name << ": contact " << i << " moved 1 mm from an edge";
    check_edge_rows(problem, q, object_name + " contact " + std::to_string(i) + " near an edge", tally);
  }
  EXPECT_GT(tally.active, 0) << object_name << ": no row was active";
  EXPECT_GT(tally.inactive, 0) << object_name << ": every row was active";
  EXPECT_GT(tally.checked, 4 * tally.skipped) << object_name << ": too many kinks skipped";
  ::testing::Test::RecordProperty(object_name + "_checked", tally.checked);
  ::testing::Test::RecordProperty(object_name + "_skipped", tally.skipped);
}

TEST(EdgeMarginRows, JacobianOnAnalyticBox) { check_gradients("analytic_box", RefineMethod::kFrogger); }
TEST(EdgeMarginRows, JacobianOnMeshBox) { check_gradients("box", RefineMethod::kFrogger); }
TEST(EdgeMarginRows, JacobianWuOnMeshBox) { check_gradients("box", RefineMethod::kWu); }

// Distance from p to the segment [a, b].
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Distance from p to the nearest of the 12 edges of the box [lower, upper].
double box_edge_distance(const Eigen::Vector3d& p, const AxisAlignedBox& box) {
  double nearest = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int corner = 0; corner < 4; ++corner) {
      Eigen::Vector3d a, b;
      a[u] = b[u] = (corner & 1) ? box.upper[u] : box.lower[u];
      a[v] = b[v] = (corner & 2) ? box.upper[v] : box.lower[v];
      a[axis] = box.lower[axis];
      b[axis] = box.upper[axis];
      nearest = std::min(nearest, segment_distance(p, a, b));
    }
  }
  return nearest;
}

// Distance from p to the nearest rim circle of a z-axis cylinder filling `box` (its AABB). For
// the faceted rod the true rim is the inscribed polygon, up to R (1 − cos(π/N)) closer.
double cylinder_rim_distance(const Eigen::Vector3d& p, const AxisAlignedBox& box) {
  const double radius = 0.5 * (box.upper.x() - box.lower.x());
  const double rho = p.head<2>().norm();
  return std::min(std::hypot(rho - radius, p.z() - box.upper.z()), std::hypot(rho - radius, p.z() - box.lower.z()));
}

void refine_with_margin(const std::string& object_name, int min_converged) {
  constexpr int kTrials = 4;
  RefineOptions options;
  options.edge_margin = kMargin;
  options.trial_time_limit_s = 20.0;
  options.max_solves_per_trial = 20;
  const RefineScenePtr scene = test::make_scene("allegro_rh", object_name, options);
  const HeuristicSampler sampler = make_sampler(*scene, test::reproducible_sampler_options());
  RefineWorkspace workspace(scene);
  SamplerWorkspace sampler_workspace(scene->robot());
  const AxisAlignedBox& aabb = scene->object().bounding_box();
  const bool rod = object_name == "thin_rod";
  const double tol = options.tolerances.edge_margin;
  const double facet_slack = rod ? 0.4e-3 : 0.0;
  int converged = 0;
  for (std::uint64_t trial = 0; trial < kTrials; ++trial) {
    const TrialResult result = run_trial(workspace, sampler, sampler_workspace, candidate_seed(77, trial));
    if (!result.feasible) continue;
    ++converged;
    const GraspEvaluation& e = result.result.evaluation;
    EXPECT_LE(e.violations.edge_margin, tol);
    ASSERT_EQ(e.edge_margins.size(), scene->num_contacts());
    for (int i = 0; i < scene->num_contacts(); ++i) {
      const Eigen::Vector3d p = e.contact_points_O.col(i);
      const double distance = rod ? cylinder_rim_distance(p, aabb) : box_edge_distance(p, aabb);
      EXPECT_GE(distance, kMargin - tol - facet_slack)
          << object_name << " trial " << trial << " contact " << i << " at " << p.transpose();
    }
  }
  EXPECT_GE(converged, min_converged) << object_name << ": " << converged << " of " << kTrials << " converged";
  ::testing::Test::RecordProperty(object_name + "_converged", converged);
}

TEST(EdgeMarginRefine, AnalyticBox) { refine_with_margin("analytic_box", 3); }
TEST(EdgeMarginRefine, MeshBox) { refine_with_margin("box", 3); }
TEST(EdgeMarginRefine, ThinRod) { refine_with_margin("thin_rod", 2); }
TEST(EdgeMarginRefine, Slab) { refine_with_margin("slab", 2); }

}  // namespace
}  // namespace frogger
