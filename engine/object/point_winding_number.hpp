#pragma once
// Fast winding number of an oriented point cloud (Barill et al. 2018): each point is a small
// oriented surface patch of area a_i, and the cloud's winding number at q is
//   w(q) = 1/(4 pi) * sum_i a_i (p_i - q) . n_i / |p_i - q|^3,
// about 1 inside the surface the points sample and 0 outside, and a smooth value in between
// across holes (the unseen side of a scan). Far clusters of the kd-tree are replaced by their
// dipole plus its first-moment correction, as WindingNumberField does for triangles.

#include <Eigen/Core>
#include <vector>

#include "object/point_kd_tree.hpp"

namespace frogger {

class PointWindingNumber {
 public:
  /// `tree` over the points (must outlive this object); `normals` unit outward normals and
  /// `areas` the patch area of each input point [m^2], indexed like the tree's input.
  PointWindingNumber(const PointKdTree& tree, const std::vector<Eigen::Vector3d>& normals,
                     const std::vector<double>& areas);

  /// Winding number at q (hierarchical approximation). Thread-safe, no allocation.
  double evaluate(const Eigen::Vector3d& q) const;

  /// The plain O(n) sum over every point (the test oracle).
  double evaluate_exact(const Eigen::Vector3d& q) const;

  /// A cluster farther than this many radii away is replaced by its dipole.
  static constexpr double kAccuracy = 2.5;

 private:
  // The near/far test reads only the first 32 bytes (centre, far_squared): one cache line holds
  // them for the two children of a node more often than with the radius after the moment.
  struct Dipole {
    Eigen::Vector3d centre;
    double far_squared = 0.0;     // (kAccuracy * radius)^2: farther than this, the dipole is used
    Eigen::Vector3d area_normal;  // sum a_i n_i
    Eigen::Matrix3d moment;       // sum a_i (p_i - centre) n_i^T
  };
  // The contribution of one point, softened within its patch radius (so that w stays bounded
  // and crosses 1/2 on the points instead of jumping there).
  static double point_term(const Eigen::Vector3d& q, const Eigen::Vector3d& p,
                           const Eigen::Vector3d& area_normal, double softening_squared);

  const PointKdTree* tree_;
  std::vector<Dipole> dipoles_;
  std::vector<Eigen::Vector3d> slot_area_normals_;  // a_i n_i in slot order
  std::vector<double> slot_softening_squared_;      // a_i / pi in slot order
};

}  // namespace frogger
