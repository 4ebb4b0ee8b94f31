#pragma once
// Generalized winding number of a triangle soup (Jacobson et al. 2013) with the hierarchical
// far-field approximation of Barill et al. 2018 over our BVH: exact solid angles near the
// query, a dipole plus its first-moment correction (second-order expansion) per distant
// cluster, so thin folded surfaces (a cup's double wall) are approximated well. It gives an inside/outside answer for meshes with
// holes (raw scans), where angle-weighted pseudonormals are not reliable.

#include <Eigen/Core>
#include <vector>

#include "object/triangle_bvh.hpp"

namespace frogger {

class WindingNumberField {
 public:
  /// Precomputes one dipole (area-weighted normal, centre, radius) per node of `bvh`, which
  /// must outlive this object.
  explicit WindingNumberField(const TriangleBvh& bvh);

  /// Winding number at q: about 1 inside a closed outward-oriented surface, 0 outside, and a
  /// smooth value in between near holes. Thread-safe, no allocation.
  double evaluate(const Eigen::Vector3d& q) const;

  /// Exact winding number by summing every triangle's solid angle (O(n); the test oracle).
  double evaluate_exact(const Eigen::Vector3d& q) const;

  std::size_t memory_bytes() const { return dipoles_.capacity() * sizeof(Dipole); }

  /// A cluster farther than this many radii away is replaced by its dipole.
  static constexpr double kAccuracy = 3.0;

 private:
  struct Dipole {
    Eigen::Vector3d centre;       // area-weighted centroid of the cluster
    Eigen::Vector3d area_normal;  // sum of area * unit normal
    Eigen::Matrix3d moment;       // sum of area * (centroid_t - centre) * normal_t^T
    double radius = 0.0;          // bounds |x - centre| over the cluster
  };
  const TriangleBvh* bvh_;
  std::vector<Dipole> dipoles_;
};

/// Signed solid angle of triangle (a, b, c) seen from q, in steradians (positive when q is
/// behind the triangle, i.e. on the side opposite its right-hand normal).
double triangle_solid_angle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace frogger
