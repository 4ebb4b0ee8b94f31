#pragma once
// Distance between two convex shapes with GJK (Gilbert–Johnson–Keerthi) on their support
// mappings: allocation-free, a few hundred nanoseconds for the box/cylinder/sphere pairs of a
// hand. The cores run through GJK, the margins (sphere and capsule radii) are subtracted after,
// so a round shape overlapping another by less than its radius still gets an exact signed
// distance. Only when the cores themselves overlap does GJK give up (separated_cores = false)
// and the caller needs a penetration-depth method.

#include <Eigen/Geometry>

#include "collision/convex_support.hpp"

namespace frogger {

struct GjkDistance {
  /// False when the cores overlap (or touch within the tolerance): distance and points unset.
  bool separated_cores = false;
  /// Signed distance of the full shapes (m): core distance minus both margins.
  double distance = 0.0;
  /// Witness points in W: p_WA on A and p_WB on B with p_WA − p_WB = distance · normal_W.
  /// When distance < 0 they are the deepest points, each inside the other shape.
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< unit, from B towards A
  int iterations = 0;
};

/// Distance between shape A posed at X_WA and shape B posed at X_WB. `tolerance` bounds the
/// gap between GJK's upper and lower bounds on the core distance at termination (m).
GjkDistance gjk_distance(const ConvexSupport& A, const Eigen::Isometry3d& X_WA, const ConvexSupport& B,
                         const Eigen::Isometry3d& X_WB, double tolerance = 1e-9);

}  // namespace frogger
