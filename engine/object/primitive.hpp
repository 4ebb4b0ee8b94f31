#pragma once
// Analytic solid primitives centred at the origin of the object frame O, with their exact signed
// distance, gradient and Hessian. They serve as object representations and as test oracles.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "object/sdf_query.hpp"

namespace frogger {

enum class PrimitiveShape : std::uint8_t { kSphere, kBox, kCylinder, kCapsule, kEllipsoid };

/// Name of a shape ("sphere", "box", ...), for messages and reports.
std::string to_string(PrimitiveShape shape);

/// An analytic primitive, centred at O; cylinder and capsule axes are O's z axis. Build it with
/// the named constructors, which validate the dimensions (InputError for <= 0, NaN or Inf).
struct Primitive {
  PrimitiveShape shape = PrimitiveShape::kSphere;
  /// Sphere, cylinder and capsule radius [m].
  double radius = 0.0;
  /// Cylinder: full length along z [m]. Capsule: length of the segment joining the two
  /// hemisphere centres [m] (total length = length + 2 radius).
  double length = 0.0;
  /// Box: full side lengths along x, y, z [m].
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Ellipsoid: semi-axes along x, y, z [m].
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Zero();

  static Primitive sphere(double radius);
  static Primitive box(const Eigen::Vector3d& size);
  static Primitive cylinder(double radius, double length);
  static Primitive capsule(double radius, double length);
  static Primitive ellipsoid(const Eigen::Vector3d& semi_axes);
};

/// Exact signed distance of `primitive` at p_OQ [m], negative inside.
double primitive_signed_distance(const Primitive& primitive, const Eigen::Vector3d& p_OQ);

/// Exact signed distance, closest point, gradient and (unless `hessian` is kNone) the Hessian of
/// the true SDF at p_OQ. Where the SDF is not differentiable (centre of a sphere, medial axis of
/// a box, ...) a valid one-sided value is returned; the Hessian there is left at zero.
void query_primitive(const Primitive& primitive, const Eigen::Vector3d& p_OQ, HessianMethod hessian,
                     SdfResult& result);

/// Volume [m^3] of the primitive.
double primitive_volume(const Primitive& primitive);

/// Rotational inertia about the centre (= centre of mass), in O, of a primitive of uniform
/// `density` [kg/m^3]; units kg m^2.
Eigen::Matrix3d primitive_inertia(const Primitive& primitive, double density);

/// Half extents of the primitive's axis-aligned bounding box [m].
Eigen::Vector3d primitive_half_extents(const Primitive& primitive);

}  // namespace frogger
