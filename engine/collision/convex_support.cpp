#include "collision/convex_support.hpp"

#include <cmath>

#include "common/error.hpp"

namespace frogger {
namespace {

double sign_or_plus(double x) { return x < 0.0 ? -1.0 : 1.0; }

}  // namespace

Eigen::Vector3d ConvexSupport::support(const Eigen::Vector3d& d) const {
  switch (kind) {
    case Kind::kPoint:
      return Eigen::Vector3d::Zero();
    case Kind::kSegment:
      return Eigen::Vector3d(0.0, 0.0, sign_or_plus(d.z()) * half_length);
    case Kind::kBox:
      return Eigen::Vector3d(sign_or_plus(d.x()) * half_extents.x(), sign_or_plus(d.y()) * half_extents.y(),
                             sign_or_plus(d.z()) * half_extents.z());
    case Kind::kCylinder: {
      const double radial = std::hypot(d.x(), d.y());
      const double scale = radial > 0.0 ? radius / radial : 0.0;
      return Eigen::Vector3d(scale * d.x(), scale * d.y(), sign_or_plus(d.z()) * half_length);
    }
    case Kind::kEllipsoid: {
      // The point of x'A⁻²x = 1 with normal along d: A² d / |A d|.
      const Eigen::Vector3d scaled = half_extents.cwiseProduct(d);
      const double norm = scaled.norm();
      if (norm == 0.0) return Eigen::Vector3d(0.0, 0.0, half_extents.z());
      return half_extents.cwiseProduct(scaled) / norm;
    }
    case Kind::kVertices: {
      const std::vector<Eigen::Vector3d>& v = *vertices;
      std::size_t best = 0;
      double best_dot = v[0].dot(d);
      for (std::size_t i = 1; i < v.size(); ++i) {
        const double dot = v[i].dot(d);
        if (dot > best_dot) {
          best_dot = dot;
          best = i;
        }
      }
      return v[best];
    }
  }
  return Eigen::Vector3d::Zero();
}

ConvexSupport convex_support(const CollisionShape& shape) {
  switch (shape.type) {
    // The primitives' mappings, without their constructors' checks (the URDF was validated).
    case ShapeType::kSphere:
      return convex_support(Primitive{.shape = PrimitiveShape::kSphere, .radius = shape.radius});
    case ShapeType::kCapsule:
      return convex_support(
          Primitive{.shape = PrimitiveShape::kCapsule, .radius = shape.radius, .length = shape.length});
    case ShapeType::kBox:
      return convex_support(Primitive{.shape = PrimitiveShape::kBox, .size = shape.box_size});
    case ShapeType::kCylinder:
      return convex_support(
          Primitive{.shape = PrimitiveShape::kCylinder, .radius = shape.radius, .length = shape.length});
    case ShapeType::kConvexMesh: break;
  }
  require(shape.hull_vertices != nullptr && !shape.hull_vertices->empty(),
          "convex support: convex mesh shape '" + shape.name + "' has no hull vertices");
  ConvexSupport s;
  s.kind = ConvexSupport::Kind::kVertices;
  s.vertices = shape.hull_vertices.get();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : *s.vertices) mean += v;
  s.interior_point = mean / static_cast<double>(s.vertices->size());
  return s;
}

ConvexSupport convex_support(const Primitive& primitive) {
  ConvexSupport s;
  switch (primitive.shape) {
    case PrimitiveShape::kSphere:
      s.kind = ConvexSupport::Kind::kPoint;
      s.margin = primitive.radius;
      break;
    case PrimitiveShape::kCapsule:
      s.kind = ConvexSupport::Kind::kSegment;
      s.half_length = 0.5 * primitive.length;
      s.margin = primitive.radius;
      break;
    case PrimitiveShape::kBox:
      s.kind = ConvexSupport::Kind::kBox;
      s.half_extents = 0.5 * primitive.size;
      break;
    case PrimitiveShape::kCylinder:
      s.kind = ConvexSupport::Kind::kCylinder;
      s.radius = primitive.radius;
      s.half_length = 0.5 * primitive.length;
      break;
    case PrimitiveShape::kEllipsoid:
      s.kind = ConvexSupport::Kind::kEllipsoid;
      s.half_extents = primitive.semi_axes;
      break;
  }
  return s;
}

}  // namespace frogger
