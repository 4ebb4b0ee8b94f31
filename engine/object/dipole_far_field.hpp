#pragma once
// The far field of a cluster of oriented surface elements (triangles or point patches), shared by
// the triangle winding number (winding_number.cpp) and the point-cloud one
// (point_winding_number.cpp): the first-order Taylor expansion of K(r) = r / |r|^3 about the
// cluster's centre, N . K(r) + tr(dK/dr M) with dK/dr = I / |r|^3 - 3 r r^T / |r|^5.

#include <Eigen/Core>

namespace frogger {

/// `area_normal` N = sum of area * unit normal, `moment` M = sum of area * (x - centre) n^T,
/// `offset` r = centre - q and `distance` = |r| > 0. Times 1/(4 pi): the winding number.
inline double dipole_far_field(const Eigen::Vector3d& area_normal, const Eigen::Matrix3d& moment,
                               const Eigen::Vector3d& offset, double distance) {
  const double inverse_cube = 1.0 / (distance * distance * distance);
  const double inverse_fifth = inverse_cube / (distance * distance);
  return area_normal.dot(offset) * inverse_cube + moment.trace() * inverse_cube -
         3.0 * offset.dot(moment * offset) * inverse_fifth;
}

}  // namespace frogger
