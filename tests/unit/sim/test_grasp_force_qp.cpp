// The grasp controller's contact-force QP against an independent oracle: the same problem,
// written out again here from its definition (4-sided pyramid as |f_x| + |f_y| ≤ μ f_n, the
// torque limits with the slack), solved by NLopt's SLSQP on random instances, with and without
// active torque limits; the QP's answer must be feasible and at least as good.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlopt.hpp>

#include "common/error.hpp"
#include "sim/grasp_force_qp.hpp"

namespace frogger {
namespace {

struct Instance {
  int nc = 4;
  int nj = 8;
  Eigen::MatrixXd G, A;
  Eigen::VectorXd w, tau0;
  GraspForceQpParameters parameters;
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// Contacts on a ball of radius 5 cm around the centre of mass, random frames with the normal
// pointing inward; random joint maps; a desired wrench about the size of a 100 g object's weight.
Instance random_instance(std::mt19937_64& rng, double torque_limit) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Instance in;
  in.G.resize(6, 3 * in.nc);
  for (int i = 0; i < in.nc; ++i) {
    const Eigen::Vector3d p = 0.05 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Vector3d n = -p.normalized();
    Eigen::Vector3d t = n.unitOrthogonal();
    Eigen::Matrix3d R;
    R << t, n.cross(t), n;
    in.G.block<3, 3>(0, 3 * i) = R;
    in.G.block<3, 3>(3, 3 * i) = skew(p) * R;
  }
  in.A = 0.05 * Eigen::MatrixXd::NullaryExpr(in.nj, 3 * in.nc, [&] { return normal(rng); });
  in.tau0 = 0.05 * Eigen::VectorXd::NullaryExpr(in.nj, [&] { return normal(rng); });
  in.w = Eigen::VectorXd::NullaryExpr(6, [&] { return normal(rng); });
  in.w.tail<3>() *= 0.03;
  in.parameters.friction_coefficient = 0.3 + 0.7 * uniform(rng);
  in.parameters.pyramid_edges = 4;
  in.parameters.min_normal_force = 0.5 * uniform(rng);
  in.parameters.torque_limit = torque_limit;
  in.parameters.torque_length = 0.04;
  in.parameters.regularization = 1e-3;
  in.parameters.slack_penalty = 10.0;
  return in;
}

// The objective of x = [f; s] straight from its definition.
double objective(const Instance& in, const std::vector<double>& x, std::vector<double>* gradient) {
  const int m = 3 * in.nc;
  const Eigen::Map<const Eigen::VectorXd> f(x.data(), m);
  const double s = x[static_cast<size_t>(m)];
  Eigen::VectorXd r = in.G * f - in.w;
  r.tail<3>() /= in.parameters.torque_length;
  const double eps = in.parameters.regularization, rho = in.parameters.slack_penalty;
  if (gradient != nullptr) {
    Eigen::VectorXd rs = r;
    rs.tail<3>() /= in.parameters.torque_length;
    const Eigen::VectorXd g = in.G.transpose() * rs + eps * f;
    for (int k = 0; k < m; ++k) (*gradient)[static_cast<size_t>(k)] = g[k];
    (*gradient)[static_cast<size_t>(m)] = rho + rho * s;
  }
  return 0.5 * r.squaredNorm() + 0.5 * eps * f.squaredNorm() + rho * s + 0.5 * rho * s * s;
}

// Linear constraints a·x ≤ b written from the problem statement.
struct Row {
  std::vector<double> a;
  double b;
};

std::vector<Row> constraints(const Instance& in) {
  const int m = 3 * in.nc;
  const double mu = in.parameters.friction_coefficient;
  std::vector<Row> rows;
  for (int i = 0; i < in.nc; ++i) {
    for (double sx : {1.0, -1.0}) {
      for (double sy : {1.0, -1.0}) {  // ±f_x ± f_y ≤ μ f_n
        Row row{std::vector<double>(static_cast<size_t>(m + 1), 0.0), 0.0};
        row.a[static_cast<size_t>(3 * i)] = sx;
        row.a[static_cast<size_t>(3 * i + 1)] = sy;
        row.a[static_cast<size_t>(3 * i + 2)] = -mu;
        rows.push_back(row);
      }
    }
    Row normal{std::vector<double>(static_cast<size_t>(m + 1), 0.0), -in.parameters.min_normal_force};
    normal.a[static_cast<size_t>(3 * i + 2)] = -1.0;  // f_n ≥ f_min
    rows.push_back(normal);
  }
  for (int j = 0; j < in.nj; ++j) {
    for (double sign : {1.0, -1.0}) {  // ±(A_j f + τ0_j) ≤ τ_max + s
      Row row{std::vector<double>(static_cast<size_t>(m + 1), 0.0), in.parameters.torque_limit - sign * in.tau0[j]};
      for (int k = 0; k < m; ++k) row.a[static_cast<size_t>(k)] = sign * in.A(j, k);
      row.a[static_cast<size_t>(m)] = -1.0;
      rows.push_back(row);
    }
  }
  Row slack{std::vector<double>(static_cast<size_t>(m + 1), 0.0), 0.0};
  slack.a[static_cast<size_t>(m)] = -1.0;
  rows.push_back(slack);
  return rows;
}

double max_violation(const std::vector<Row>& rows, const std::vector<double>& x) {
  double worst = 0.0;
  for (const Row& row : rows) {
    double value = -row.b;
    for (size_t k = 0; k < x.size(); ++k) value += row.a[k] * x[k];
    worst = std::max(worst, value);
  }
  return worst;
}

double oracle_objective(unsigned n, const double* x, double* grad, void* data) {
  const Instance& in = *static_cast<const Instance*>(data);
  const std::vector<double> xv(x, x + n);
  std::vector<double> g(n);
  const double value = objective(in, xv, grad != nullptr ? &g : nullptr);
  if (grad != nullptr) std::copy(g.begin(), g.end(), grad);
  return value;
}

double oracle_constraint(unsigned n, const double* x, double* grad, void* data) {
  const Row& row = *static_cast<const Row*>(data);
  double value = -row.b;
  for (unsigned k = 0; k < n; ++k) {
    value += row.a[k] * x[k];
    if (grad != nullptr) grad[k] = row.a[k];
  }
  return value;
}

// SLSQP from a strictly feasible start (f_n above f_min, slack above every torque).
std::vector<double> oracle_solve(const Instance& in, const std::vector<Row>& rows) {
  const int m = 3 * in.nc;
  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(m + 1));
  opt.set_min_objective(oracle_objective, const_cast<Instance*>(&in));
  for (const Row& row : rows) opt.add_inequality_constraint(oracle_constraint, const_cast<Row*>(&row), 1e-12);
  opt.set_xtol_rel(1e-12);
  opt.set_ftol_rel(1e-15);
  opt.set_maxeval(20000);
  std::vector<double> x(static_cast<size_t>(m + 1), 0.0);
  for (int i = 0; i < in.nc; ++i) x[static_cast<size_t>(3 * i + 2)] = in.parameters.min_normal_force + 0.1;
  x[static_cast<size_t>(m)] = 10.0;
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // SLSQP stops at rounding noise near the optimum; its point is still usable.
  }
  return x;
}

void expect_matches_oracle(const Instance& in, bool full_problem, int& torque_active) {
  GraspForceQp qp(in.nc, in.nj, 4);
  const GraspForceQpResult& r = qp.solve(in.G, in.w, in.A, in.tau0, in.parameters, full_problem);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  std::vector<double> x(r.f.data(), r.f.data() + r.f.size());
  x.push_back(r.torque_excess);
  const std::vector<Row> rows = constraints(in);
  EXPECT_LE(max_violation(rows, x), 1e-9);
  const std::vector<double> oracle = oracle_solve(in, rows);
  EXPECT_LE(max_violation(rows, oracle), 1e-7);
  const double ours = objective(in, x, nullptr), theirs = objective(in, oracle, nullptr);
  EXPECT_NEAR(r.objective + 0.5 * in.w.head<3>().squaredNorm() +
                  0.5 * (in.w.tail<3>() / in.parameters.torque_length).squaredNorm(),
              ours, 1e-9 * (1.0 + std::abs(ours)));
  EXPECT_LE(ours, theirs + 1e-8 * (1.0 + std::abs(theirs)));
  EXPECT_NEAR(ours, theirs, 1e-6 * (1.0 + std::abs(theirs)));
  // Strictly convex: the minimizers agree too.
  for (size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(x[k], oracle[k], 1e-4) << "variable " << k;
  torque_active += r.used_full_problem ? 1 : 0;
}

TEST(GraspForceQp, MatchesSlsqpOracleWithoutActiveTorqueLimits) {
  std::mt19937_64 rng(7);
  int used_full = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Instance in = random_instance(rng, 100.0);
    SCOPED_TRACE(trial);
    expect_matches_oracle(in, false, used_full);
  }
  EXPECT_EQ(used_full, 0);  // the relaxation was optimal every time
}

TEST(GraspForceQp, MatchesSlsqpOracleWithTorqueLimits) {
  std::mt19937_64 rng(11);
  int used_full = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Instance in = random_instance(rng, 0.08);
    SCOPED_TRACE(trial);
    expect_matches_oracle(in, false, used_full);
  }
  EXPECT_GE(used_full, 10);  // the limits mattered in most instances
}

TEST(GraspForceQp, FullProblemAgreesWithTheTwoPassSolve) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Instance in = random_instance(rng, trial % 2 == 0 ? 100.0 : 0.08);
    GraspForceQp a(in.nc, in.nj, 4), b(in.nc, in.nj, 4);
    const GraspForceQpResult& ra = a.solve(in.G, in.w, in.A, in.tau0, in.parameters, false);
    const GraspForceQpResult& rb = b.solve(in.G, in.w, in.A, in.tau0, in.parameters, true);
    EXPECT_LE((ra.f - rb.f).norm(), 1e-7 * (1.0 + rb.f.norm()));
    EXPECT_NEAR(ra.torque_excess, rb.torque_excess, 1e-9);
  }
}

// Unlimited torques and a reachable wrench: G f* = w_des. With w_des = 0 on four contacts in
// opposing pairs (their f_min normal forces cancel), the forces are the minimum normal forces.
TEST(GraspForceQp, ReachesAFeasibleWrenchAndSqueezesAtMinimumForce) {
  std::mt19937_64 rng(3);
  Instance in = random_instance(rng, 100.0);
  in.parameters.regularization = 1e-9;
  // A wrench the contacts can make: G f for f inside every cone, with f_n above f_min.
  Eigen::VectorXd f(3 * in.nc);
  for (int i = 0; i < in.nc; ++i) f.segment<3>(3 * i) << 0.1, -0.05, in.parameters.min_normal_force + 1.0;
  in.w = in.G * f;
  GraspForceQp qp(in.nc, in.nj, 4);
  const GraspForceQpResult& r = qp.solve(in.G, in.w, in.A, in.tau0, in.parameters);
  EXPECT_LE((in.G * r.f - in.w).norm(), 1e-6);

  const Eigen::Vector3d points[4] = {{0.04, 0, 0}, {-0.04, 0, 0}, {0, 0.04, 0}, {0, -0.04, 0}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d n = -points[i].normalized();
    Eigen::Matrix3d R;
    R << n.unitOrthogonal(), n.cross(n.unitOrthogonal()), n;
    in.G.block<3, 3>(0, 3 * i) = R;
    in.G.block<3, 3>(3, 3 * i) = skew(points[i]) * R;
  }
  in.parameters.min_normal_force = 0.7;
  in.w.setZero();
  const GraspForceQpResult& squeeze = qp.solve(in.G, in.w, in.A, in.tau0, in.parameters);
  for (int i = 0; i < in.nc; ++i) {
    EXPECT_NEAR(squeeze.f[3 * i + 2], 0.7, 1e-6);
    EXPECT_NEAR(squeeze.f.segment<2>(3 * i).norm(), 0.0, 1e-6);
  }
}

// ns-sided pyramids: every edge (μ cos 2πk/ns, μ sin 2πk/ns, 1) lies on two facets, the
// circumscribing cone's directions at the facet midpoints are cut off (inner approximation).
TEST(GraspForceQp, PyramidFacetsContainTheEdges) {
  for (int ns : {3, 4, 6, 8}) {
    GraspForceQp qp(1, 0, ns);
    GraspForceQpParameters p;
    p.pyramid_edges = ns;
    p.friction_coefficient = 0.6;
    const Eigen::MatrixXd G = Eigen::MatrixXd::Identity(6, 3);
    qp.solve(G, Eigen::VectorXd::Zero(6), Eigen::MatrixXd::Zero(0, 3), Eigen::VectorXd::Zero(0), p);
    const Eigen::MatrixXd facets = qp.C().topLeftCorner(ns, 3);
    for (int k = 0; k < ns; ++k) {
      const double a = 2.0 * 3.14159265358979323846 * k / ns;
      const Eigen::Vector3d edge(0.6 * std::cos(a), 0.6 * std::sin(a), 1.0);
      const Eigen::VectorXd values = facets * edge;
      EXPECT_LE(values.maxCoeff(), 1e-12);
      EXPECT_EQ((values.array().abs() < 1e-12).count(), 2) << "ns " << ns << " edge " << k;
      const double mid = a + 3.14159265358979323846 / ns;
      const Eigen::Vector3d outside(0.6 * std::cos(mid), 0.6 * std::sin(mid), 1.0);
      EXPECT_GT((facets * outside).maxCoeff(), 0.0);
    }
  }
}

TEST(GraspForceQp, RejectsBadInput) {
  EXPECT_THROW(GraspForceQp(0, 4, 4), InputError);
  EXPECT_THROW(GraspForceQp(2, 4, 2), InputError);
  GraspForceQp qp(2, 1, 4);
  GraspForceQpParameters p;
  const Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, 6), A = Eigen::MatrixXd::Zero(1, 6);
  const Eigen::VectorXd w = Eigen::VectorXd::Zero(6), tau0 = Eigen::VectorXd::Zero(1);
  EXPECT_THROW(qp.solve(Eigen::MatrixXd::Zero(6, 3), w, A, tau0, p), InputError);
  p.friction_coefficient = -1.0;
  EXPECT_THROW(qp.solve(G, w, A, tau0, p), InputError);
  p = GraspForceQpParameters{};
  p.pyramid_edges = 6;
  EXPECT_THROW(qp.solve(G, w, A, tau0, p), InputError);
}

}  // namespace
}  // namespace frogger
