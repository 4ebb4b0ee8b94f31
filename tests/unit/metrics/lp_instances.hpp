#pragma once
// Seeded generators of min-weight LP instances: structured grasps (force closure and not),
// unstructured W, and the degenerate families the solver must survive.

#include <Eigen/Core>
#include <Eigen/QR>
#include <random>
#include <string>
#include <vector>

#include "metrics/friction_pyramid.hpp"
#include "metrics/wrench_matrix.hpp"
#include "metrics_test_support.hpp"

namespace frogger::testing {

struct LpInstance {
  std::string family;
  Matrix6X W;
  bool structured_full_rank = false;  ///< a generic grasp with >= 3 contacts (W of rank 6)
};

class LpInstanceGenerator {
 public:
  explicit LpInstanceGenerator(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  FrictionPyramid random_pyramid() {
    static constexpr int kSides[] = {3, 4, 4, 5, 6, 8};
    return FrictionPyramid(uniform(0.1, 1.2), kSides[integer(0, 5)]);
  }

  Matrix6X wrench_matrix(const FrictionPyramid& pyramid, const Eigen::Matrix3Xd& p,
                         const Eigen::Matrix3Xd& n) {
    WrenchMatrixData data;
    compute_wrench_matrix(pyramid, p, n, false, data);
    return data.W;
  }

  /// Contacts on a sphere about an off-origin centre; inward normals tilted by up to `noise`.
  LpInstance grasp(int nc, double noise, const std::string& family) {
    const FrictionPyramid pyramid = random_pyramid();
    const double radius = uniform(0.02, 0.1);
    const Eigen::Vector3d centre(uniform(-0.03, 0.03), uniform(-0.03, 0.03), uniform(-0.03, 0.03));
    SphereContacts c = random_sphere_contacts(rng_, nc, radius, centre);
    for (int i = 0; i < nc; ++i) {
      c.n.col(i) = (c.n.col(i) + noise * random_unit(rng_)).normalized();
    }
    return {family, wrench_matrix(pyramid, c.p, c.n), nc >= 3};
  }

  LpInstance random_normals() {
    const int nc = integer(2, 5);
    const FrictionPyramid pyramid = random_pyramid();
    Eigen::Matrix3Xd p(3, nc), n(3, nc);
    for (int i = 0; i < nc; ++i) {
      p.col(i) = 0.05 * random_unit(rng_) * uniform(0.5, 1.0);
      n.col(i) = random_unit(rng_);
    }
    return {"random normals", wrench_matrix(pyramid, p, n), nc >= 3};
  }

  LpInstance unstructured() {
    const int m = integer(7, 48);
    Matrix6X W(6, m);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (Eigen::Index k = 0; k < W.size(); ++k) W.data()[k] = gauss(rng_);
    Eigen::Matrix<double, 6, 1> offset;
    for (int r = 0; r < 6; ++r) offset[r] = gauss(rng_);
    W.colwise() += uniform(0.0, 1.5) * offset;
    return {"unstructured", W, false};
  }

  LpInstance duplicate_columns() {
    LpInstance base = grasp(integer(3, 4), 0.3, "duplicate columns");
    const int extra = integer(1, 6);
    Matrix6X W(6, base.W.cols() + extra);
    W.leftCols(base.W.cols()) = base.W;
    for (int k = 0; k < extra; ++k) {
      W.col(base.W.cols() + k) = base.W.col(integer(0, static_cast<int>(base.W.cols()) - 1));
    }
    base.W = W;
    base.structured_full_rank = false;  // keep the sign check to generic grasps
    return base;
  }

  LpInstance one_side() {
    const int nc = integer(2, 5);
    const FrictionPyramid pyramid = random_pyramid();
    Eigen::Matrix3Xd p(3, nc), n(3, nc);
    for (int i = 0; i < nc; ++i) {
      Eigen::Vector3d u;
      do {
        u = random_unit(rng_);
      } while (u.z() < 0.9);  // normals within 26 deg of -z, cones at most 50 deg wide
      p.col(i) = 0.05 * u;
      n.col(i) = -u;
    }
    return {"one side", wrench_matrix(pyramid, p, n), false};
  }

  LpInstance coplanar() {
    const int nc = integer(2, 5);
    const FrictionPyramid pyramid = random_pyramid();
    Eigen::Matrix3Xd p(3, nc), n(3, nc);
    for (int i = 0; i < nc; ++i) {
      const double angle = uniform(-3.14159, 3.14159);
      const Eigen::Vector3d u(std::cos(angle), std::sin(angle), 0.0);
      p.col(i) = 0.04 * u;
      n.col(i) = -u;
    }
    return {"coplanar", wrench_matrix(pyramid, p, n), false};
  }

  LpInstance collinear() {
    const int nc = integer(2, 5);
    const FrictionPyramid pyramid = random_pyramid();
    Eigen::Matrix3Xd p(3, nc), n(3, nc);
    for (int i = 0; i < nc; ++i) {
      p.col(i) = Eigen::Vector3d(uniform(-0.05, 0.05), 0.0, 0.0);
      n.col(i) = random_unit(rng_);
    }
    return {"collinear", wrench_matrix(pyramid, p, n), false};
  }

  LpInstance antipodal() {
    const FrictionPyramid pyramid = random_pyramid();
    const Eigen::Vector3d u = random_unit(rng_);
    const double r = uniform(0.02, 0.08);
    Eigen::Matrix3Xd p(3, 2), n(3, 2);
    p.col(0) = r * u;
    p.col(1) = -r * u;
    n.col(0) = -u;
    n.col(1) = u;
    return {"antipodal", wrench_matrix(pyramid, p, n), false};
  }

  LpInstance rank_deficient() {
    LpInstance base = grasp(integer(3, 5), 0.3, "rank deficient");
    const int rank = integer(2, 5);
    Eigen::Matrix<double, 6, 6> random = Eigen::Matrix<double, 6, 6>::Random();
    const Eigen::Matrix<double, 6, 6> Q =
        Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(random).householderQ();
    const Eigen::Matrix<double, 6, Eigen::Dynamic> U = Q.leftCols(rank);
    base.W = U * (U.transpose() * base.W);
    base.structured_full_rank = false;
    return base;
  }

  LpInstance same_point() {
    const int nc = integer(2, 5);
    const FrictionPyramid pyramid = random_pyramid();
    Eigen::Matrix3Xd p(3, nc), n(3, nc);
    const Eigen::Vector3d point = 0.05 * random_unit(rng_);
    for (int i = 0; i < nc; ++i) {
      p.col(i) = point;
      n.col(i) = random_unit(rng_);
    }
    return {"same point", wrench_matrix(pyramid, p, n), false};
  }

  LpInstance infeasible() {
    LpInstance base = unstructured();
    base.family = "infeasible";
    base.W.row(integer(0, 5)).setConstant(uniform(0.1, 2.0));  // no balance: row sum stays > 0
    return base;
  }

  LpInstance large() { return grasp(8, 0.4, "large (m = 64)"); }

  std::mt19937& rng() { return rng_; }

 private:
  std::mt19937 rng_;
};

/// The full mix used by the oracle test (1110 instances).
inline std::vector<LpInstance> oracle_instances(unsigned seed) {
  LpInstanceGenerator gen(seed);
  std::vector<LpInstance> out;
  for (int k = 0; k < 300; ++k)
    out.push_back(gen.grasp(gen.integer(2, 6), gen.uniform(0.0, 0.6), "grasp"));
  for (int k = 0; k < 100; ++k) out.push_back(gen.random_normals());
  for (int k = 0; k < 200; ++k) out.push_back(gen.unstructured());
  for (int k = 0; k < 60; ++k) out.push_back(gen.duplicate_columns());
  for (int k = 0; k < 60; ++k) out.push_back(gen.one_side());
  for (int k = 0; k < 60; ++k) out.push_back(gen.coplanar());
  for (int k = 0; k < 60; ++k) out.push_back(gen.collinear());
  for (int k = 0; k < 60; ++k) out.push_back(gen.antipodal());
  for (int k = 0; k < 80; ++k) out.push_back(gen.rank_deficient());
  for (int k = 0; k < 50; ++k) out.push_back(gen.same_point());
  for (int k = 0; k < 40; ++k) out.push_back(gen.infeasible());
  for (int k = 0; k < 40; ++k) out.push_back(gen.large());
  return out;
}

}  // namespace frogger::testing
