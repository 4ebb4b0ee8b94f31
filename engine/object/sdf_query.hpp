#pragma once
// Inputs and outputs of one signed-distance query. Everything is expressed in the object frame O,
// lengths in metres; the distance is negative inside the object.

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace frogger {

/// How SdfResult::hessian is computed for mesh objects (analytic primitives always return their
/// exact Hessian, whatever is chosen, except kNone which skips it).
enum class HessianMethod : std::uint8_t {
  /// No Hessian: SdfResult::hessian is set to zero (cheapest).
  kNone,
  /// Deterministic: the Jacobian of a smooth normal field (angle-weighted vertex normals
  /// interpolated barycentrically at the closest point). SdfResult::smooth_gradient is that
  /// field; the pair is consistent under finite differences inside each closest-feature region.
  kSmooth,
  /// The FRoGGeR paper's estimate (method.md §5): finite differences of the gradient along two
  /// random unit directions with step 10 x mean edge length, symmetrised. Needs
  /// SdfQueryOptions::rng; the result depends on the generator's state.
  kPaper,
};

/// Options of one query. Cheap to copy; the default is what the refiner uses today.
struct SdfQueryOptions {
  /// kSmooth is the default until the refiner benchmark shows which converges better.
  HessianMethod hessian = HessianMethod::kSmooth;
  /// Random directions for HessianMethod::kPaper (required then, unused otherwise). The caller
  /// owns and seeds it, so a request is reproducible; it is advanced by each kPaper query.
  std::mt19937_64* rng = nullptr;
};

/// Result of one query at a point Q (all in frame O).
struct SdfResult {
  /// Signed distance from Q to the surface [m]; negative inside.
  double distance = 0.0;
  /// p_OC: the closest point C on the surface [m].
  Eigen::Vector3d closest_point = Eigen::Vector3d::Zero();
  /// Gradient of the signed distance (unit length, points outward): sign·(p−c)/‖p−c‖ away from
  /// the surface, the (pseudo)normal of the closest feature on or very near it.
  Eigen::Vector3d gradient = Eigen::Vector3d::UnitZ();
  /// The unit normal field whose Jacobian is `hessian` when HessianMethod::kSmooth is used on a
  /// mesh; equal to `gradient` otherwise (and always for primitives).
  Eigen::Vector3d smooth_gradient = Eigen::Vector3d::UnitZ();
  /// Second derivative [1/m] per HessianMethod (see there); zero for kNone.
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  /// Index of the mesh triangle holding the closest point; -1 for primitives.
  std::int32_t triangle = -1;
};

}  // namespace frogger
