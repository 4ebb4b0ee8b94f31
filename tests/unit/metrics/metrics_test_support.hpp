#pragma once
// Shared fixtures for the metrics tests: seeded random grasps, and a smooth synthetic map
// q -> (p_i, n_i) that puts each contact on a sphere, with its exact Jacobians.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "metrics/contact_kinematics.hpp"

namespace frogger::testing {

inline Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v << gauss(rng), gauss(rng), gauss(rng);
  } while (v.norm() < 1e-3);
  return v.normalized();
}

/// Contacts on a sphere of radius r about `centre` (object frame), inward normals.
struct SphereContacts {
  Eigen::Matrix3Xd p;
  Eigen::Matrix3Xd n;
};

inline SphereContacts random_sphere_contacts(std::mt19937& rng, int nc, double radius,
                                             const Eigen::Vector3d& centre) {
  SphereContacts c{Eigen::Matrix3Xd(3, nc), Eigen::Matrix3Xd(3, nc)};
  for (int i = 0; i < nc; ++i) {
    const Eigen::Vector3d u = random_unit(rng);
    c.p.col(i) = centre + radius * u;
    c.n.col(i) = -u;
  }
  return c;
}

/// q (n) -> angles = M q + angles0 (2 per contact: azimuth, elevation) -> u on the unit sphere,
/// p_i = centre + r u_i, n_i = -u_i. Couples every joint to every contact, like a real hand.
struct SphereContactMap {
  int num_contacts;
  double radius;
  Eigen::Vector3d centre;
  Eigen::MatrixXd M;        // 2nc x n
  Eigen::VectorXd angles0;  // 2nc

  static SphereContactMap random(std::mt19937& rng, int nc, int n, double radius) {
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    SphereContactMap map{nc, radius, Eigen::Vector3d(0.01, -0.02, 0.015),
                         Eigen::MatrixXd(2 * nc, n), Eigen::VectorXd(2 * nc)};
    for (Eigen::Index r = 0; r < map.M.rows(); ++r) {
      for (Eigen::Index c = 0; c < map.M.cols(); ++c) map.M(r, c) = 0.3 * uni(rng);
    }
    for (int i = 0; i < nc; ++i) {
      map.angles0[2 * i] = 3.14159 * uni(rng);
      map.angles0[2 * i + 1] = 1.2 * uni(rng);
    }
    return map;
  }

  void evaluate(const Eigen::VectorXd& q, Eigen::Matrix3Xd& p, Eigen::Matrix3Xd& n,
                ContactKinematics* kin = nullptr) const {
    const Eigen::VectorXd angles = M * q + angles0;
    p.resize(3, num_contacts);
    n.resize(3, num_contacts);
    if (kin != nullptr) {
      kin->dn_dp.resize(3, 3 * num_contacts);
      kin->J.resize(3 * num_contacts, q.size());
    }
    for (int i = 0; i < num_contacts; ++i) {
      const double az = angles[2 * i], el = angles[2 * i + 1];
      const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      p.col(i) = centre + radius * u;
      n.col(i) = -u;
      if (kin == nullptr) continue;
      Eigen::Matrix<double, 3, 2> du;
      du.col(0) << -std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), 0.0;
      du.col(1) << -std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el);
      kin->J.middleRows(3 * i, 3) = radius * du * M.middleRows(2 * i, 2);
      // Sphere SDF: Hess s = (I - u u^T)/r, so dn/dp = -(I - n n^T) Hess s = -(I - u u^T)/r.
      kin->dn_dp.middleCols<3>(3 * i) = -(Eigen::Matrix3d::Identity() - u * u.transpose()) / radius;
    }
  }
};

}  // namespace frogger::testing
