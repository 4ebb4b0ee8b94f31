#include "object/primitive.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace frogger {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Below this radius the direction from an axis or centre is numerically meaningless.
constexpr double kTinyLength = 1e-12;

bool is_positive_finite(double value) { return std::isfinite(value) && value > 0.0; }

void require_dimension(double value, const std::string& shape, const std::string& field) {
  require(is_positive_finite(value), "primitive " + shape + ": " + field +
                                         " must be a positive finite length in metres, got " +
                                         std::to_string(value));
}

double sign_of(double value) { return value < 0.0 ? -1.0 : 1.0; }

void query_sphere(double radius, const Vector3d& p, bool want_hessian, SdfResult& r) {
  const double norm = p.norm();
  r.distance = norm - radius;
  r.gradient = norm > kTinyLength ? Vector3d(p / norm) : Vector3d::UnitZ();
  r.closest_point = radius * r.gradient;
  r.hessian.setZero();
  if (want_hessian && norm > kTinyLength) {
    r.hessian = (Matrix3d::Identity() - r.gradient * r.gradient.transpose()) / norm;
  }
}

void query_box(const Vector3d& size, const Vector3d& p, bool want_hessian, SdfResult& r) {
  const Vector3d half = 0.5 * size;
  const Vector3d excess = p.cwiseAbs() - half;
  r.hessian.setZero();
  if ((excess.array() > 0.0).any()) {
    // Outside: the SDF is the norm of the per-axis overshoot; only overshooting axes vary it.
    Vector3d offset = Vector3d::Zero();
    Matrix3d active = Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) {
      if (excess[i] > 0.0) {
        offset[i] = sign_of(p[i]) * excess[i];
        active(i, i) = 1.0;
      }
    }
    const double distance = offset.norm();
    r.distance = distance;
    r.gradient = offset / distance;
    r.closest_point = p - offset;
    if (want_hessian) r.hessian = (active - r.gradient * r.gradient.transpose()) / distance;
    return;
  }
  // Inside: distance to the nearest face plane, linear, so a zero Hessian.
  int axis = 0;
  excess.maxCoeff(&axis);
  r.distance = excess[axis];
  r.gradient = sign_of(p[axis]) * Vector3d::Unit(axis);
  r.closest_point = p;
  r.closest_point[axis] = sign_of(p[axis]) * half[axis];
}

void query_cylinder(double radius, double length, const Vector3d& p, bool want_hessian,
                    SdfResult& r) {
  const double half_length = 0.5 * length;
  const double rho = std::hypot(p.x(), p.y());
  const bool on_axis = rho <= kTinyLength;
  const Vector3d e_rho = on_axis ? Vector3d::UnitX() : Vector3d(p.x() / rho, p.y() / rho, 0.0);
  const Vector3d e_axial(0.0, 0.0, sign_of(p.z()));
  // Hessian of rho = |p_xy|: curvature of the radial coordinate.
  Matrix3d hess_rho = Matrix3d::Zero();
  if (!on_axis) {
    hess_rho.topLeftCorner<2, 2>().setIdentity();
    hess_rho -= e_rho * e_rho.transpose();
    hess_rho /= rho;
  }
  const double radial = rho - radius;
  const double axial = std::abs(p.z()) - half_length;
  const Vector3d rim_point = radius * e_rho + half_length * e_axial;
  r.hessian.setZero();
  if (radial > 0.0 && axial > 0.0) {
    // Closest to the rim circle: s = |(radial, axial)|, chain rule through rho and |z|.
    const double distance = std::hypot(radial, axial);
    const double u_r = radial / distance;
    const double u_a = axial / distance;
    r.distance = distance;
    r.gradient = u_r * e_rho + u_a * e_axial;
    r.closest_point = rim_point;
    if (want_hessian) {
      r.hessian = (u_a * u_a / distance) * e_rho * e_rho.transpose() -
                  (u_r * u_a / distance) *
                      (e_rho * e_axial.transpose() + e_axial * e_rho.transpose()) +
                  (u_r * u_r / distance) * e_axial * e_axial.transpose() + u_r * hess_rho;
    }
    return;
  }
  if (radial > axial) {
    // Side wall is nearest (inside or outside): s = rho - radius.
    r.distance = radial;
    r.gradient = e_rho;
    r.closest_point = Vector3d(radius * e_rho.x(), radius * e_rho.y(), p.z());
    if (want_hessian) r.hessian = hess_rho;
    return;
  }
  // A cap is nearest: s = |z| - half_length, linear.
  r.distance = axial;
  r.gradient = e_axial;
  r.closest_point = Vector3d(p.x(), p.y(), e_axial.z() * half_length);
}

void query_capsule(double radius, double length, const Vector3d& p, bool want_hessian,
                   SdfResult& r) {
  const double half_length = 0.5 * length;
  const bool beside_segment = std::abs(p.z()) < half_length;
  const Vector3d segment_point(0.0, 0.0, std::clamp(p.z(), -half_length, half_length));
  const Vector3d offset = p - segment_point;
  const double norm = offset.norm();
  r.distance = norm - radius;
  r.gradient = norm > kTinyLength ? Vector3d(offset / norm) : Vector3d::UnitX();
  r.closest_point = segment_point + radius * r.gradient;
  r.hessian.setZero();
  if (want_hessian && norm > kTinyLength) {
    // d(offset)/dp drops the axial direction while the segment point slides along with p.
    Matrix3d d_offset = Matrix3d::Identity();
    if (beside_segment) d_offset(2, 2) = 0.0;
    r.hessian = (Matrix3d::Identity() - r.gradient * r.gradient.transpose()) * d_offset / norm;
  }
}

// Root t of sum_i (e_i y_i / (e_i^2 + t))^2 = 1 on t > -e_last^2 (e sorted descending, all
// y_i > 0): the Lagrange multiplier of the closest point x_i = e_i^2 y_i / (e_i^2 + t). The
// function is strictly decreasing there, so bisection on a guaranteed bracket is robust.
template <int N>
double ellipsoid_multiplier(const std::array<double, N>& e, const std::array<double, N>& y) {
  const double e_last = e[N - 1];
  double sum_squares = 0.0;
  for (int i = 0; i < N; ++i) sum_squares += (e[i] * y[i]) * (e[i] * y[i]);
  double low = -e_last * e_last + e_last * y[N - 1];
  double high = std::sqrt(sum_squares) - e_last * e_last;
  for (int iteration = 0; iteration < 400; ++iteration) {
    const double mid = 0.5 * (low + high);
    if (mid <= low || mid >= high) break;
    double value = -1.0;
    for (int i = 0; i < N; ++i) {
      const double term = e[i] * y[i] / (e[i] * e[i] + mid);
      value += term * term;
    }
    (value > 0.0 ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

// Closest point on the ellipse x0^2/e0^2 + x1^2/e1^2 = 1 to (y0, y1), first quadrant, e0 >= e1.
std::array<double, 2> closest_on_ellipse(double e0, double e1, double y0, double y1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double t = ellipsoid_multiplier<2>({e0, e1}, {y0, y1});
      return {e0 * e0 * y0 / (e0 * e0 + t), e1 * e1 * y1 / (e1 * e1 + t)};
    }
    return {0.0, e1};
  }
  const double denominator = e0 * e0 - e1 * e1;
  if (e0 * y0 < denominator) {
    const double x0 = e0 * e0 * y0 / denominator;
    const double ratio = x0 / e0;
    return {x0, e1 * std::sqrt(std::max(0.0, 1.0 - ratio * ratio))};
  }
  return {e0, 0.0};
}

// Closest point on the ellipsoid to y, first octant, e sorted descending.
std::array<double, 3> closest_on_ellipsoid(const std::array<double, 3>& e,
                                           const std::array<double, 3>& y) {
  if (y[2] > 0.0) {
    if (y[1] > 0.0) {
      if (y[0] > 0.0) {
        const double t = ellipsoid_multiplier<3>(e, y);
        return {e[0] * e[0] * y[0] / (e[0] * e[0] + t), e[1] * e[1] * y[1] / (e[1] * e[1] + t),
                e[2] * e[2] * y[2] / (e[2] * e[2] + t)};
      }
      const auto x = closest_on_ellipse(e[1], e[2], y[1], y[2]);
      return {0.0, x[0], x[1]};
    }
    if (y[0] > 0.0) {
      const auto x = closest_on_ellipse(e[0], e[2], y[0], y[2]);
      return {x[0], 0.0, x[1]};
    }
    return {0.0, 0.0, e[2]};
  }
  // On the plane of the shortest axis: inside, the closest point may leave that plane.
  const double denominator0 = e[0] * e[0] - e[2] * e[2];
  const double denominator1 = e[1] * e[1] - e[2] * e[2];
  if (e[0] * y[0] < denominator0 && e[1] * y[1] < denominator1) {
    const double ratio0 = e[0] * y[0] / denominator0;
    const double ratio1 = e[1] * y[1] / denominator1;
    const double remainder = 1.0 - ratio0 * ratio0 - ratio1 * ratio1;
    if (remainder > 0.0) return {e[0] * ratio0, e[1] * ratio1, e[2] * std::sqrt(remainder)};
  }
  const auto x = closest_on_ellipse(e[0], e[1], y[0], y[1]);
  return {x[0], x[1], 0.0};
}

void query_ellipsoid(const Vector3d& semi_axes, const Vector3d& p, bool want_hessian,
                     SdfResult& r) {
  // Sort the axes descending, solve in the first octant, then map back.
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return semi_axes[a] > semi_axes[b]; });
  std::array<double, 3> e{};
  std::array<double, 3> y{};
  for (int i = 0; i < 3; ++i) {
    e[i] = semi_axes[order[i]];
    y[i] = std::abs(p[order[i]]);
  }
  const auto x = closest_on_ellipsoid(e, y);
  Vector3d closest;
  for (int i = 0; i < 3; ++i) closest[order[i]] = std::copysign(x[i], p[order[i]]);
  const Vector3d inverse_squares = semi_axes.cwiseProduct(semi_axes).cwiseInverse();
  const bool inside = p.cwiseProduct(p).dot(inverse_squares) < 1.0;
  const Vector3d normal_direction = closest.cwiseProduct(inverse_squares);
  const double normal_norm = normal_direction.norm();
  const Vector3d normal = normal_direction / normal_norm;
  r.closest_point = closest;
  r.distance = (inside ? -1.0 : 1.0) * (p - closest).norm();
  // The surface normal at the closest point is the SDF gradient, and stays accurate near C.
  r.gradient = normal;
  r.hessian.setZero();
  if (want_hessian) {
    // Shape operator S = P diag(1/a^2) P / |x/a^2|, then H = S (I + s S)^-1 (parallel surfaces).
    const Matrix3d tangent = Matrix3d::Identity() - normal * normal.transpose();
    const Matrix3d shape = tangent * inverse_squares.asDiagonal() * tangent / normal_norm;
    const Matrix3d hessian =
        shape * (Matrix3d::Identity() + r.distance * shape).inverse();
    r.hessian = 0.5 * (hessian + hessian.transpose());
  }
}

}  // namespace

std::string to_string(PrimitiveShape shape) {
  switch (shape) {
    case PrimitiveShape::kSphere: return "sphere";
    case PrimitiveShape::kBox: return "box";
    case PrimitiveShape::kCylinder: return "cylinder";
    case PrimitiveShape::kCapsule: return "capsule";
    case PrimitiveShape::kEllipsoid: return "ellipsoid";
  }
  return "unknown";
}

Primitive Primitive::sphere(double radius) {
  require_dimension(radius, "sphere", "radius");
  Primitive p;
  p.shape = PrimitiveShape::kSphere;
  p.radius = radius;
  return p;
}

Primitive Primitive::box(const Vector3d& size) {
  require_dimension(size.x(), "box", "size.x");
  require_dimension(size.y(), "box", "size.y");
  require_dimension(size.z(), "box", "size.z");
  Primitive p;
  p.shape = PrimitiveShape::kBox;
  p.size = size;
  return p;
}

Primitive Primitive::cylinder(double radius, double length) {
  require_dimension(radius, "cylinder", "radius");
  require_dimension(length, "cylinder", "length");
  Primitive p;
  p.shape = PrimitiveShape::kCylinder;
  p.radius = radius;
  p.length = length;
  return p;
}

Primitive Primitive::capsule(double radius, double length) {
  require_dimension(radius, "capsule", "radius");
  require_dimension(length, "capsule", "length");
  Primitive p;
  p.shape = PrimitiveShape::kCapsule;
  p.radius = radius;
  p.length = length;
  return p;
}

Primitive Primitive::ellipsoid(const Vector3d& semi_axes) {
  require_dimension(semi_axes.x(), "ellipsoid", "semi_axes.x");
  require_dimension(semi_axes.y(), "ellipsoid", "semi_axes.y");
  require_dimension(semi_axes.z(), "ellipsoid", "semi_axes.z");
  Primitive p;
  p.shape = PrimitiveShape::kEllipsoid;
  p.semi_axes = semi_axes;
  return p;
}

void query_primitive(const Primitive& primitive, const Vector3d& p_OQ, HessianMethod hessian,
                     SdfResult& result) {
  const bool want_hessian = hessian != HessianMethod::kNone;
  switch (primitive.shape) {
    case PrimitiveShape::kSphere: query_sphere(primitive.radius, p_OQ, want_hessian, result); break;
    case PrimitiveShape::kBox: query_box(primitive.size, p_OQ, want_hessian, result); break;
    case PrimitiveShape::kCylinder:
      query_cylinder(primitive.radius, primitive.length, p_OQ, want_hessian, result);
      break;
    case PrimitiveShape::kCapsule:
      query_capsule(primitive.radius, primitive.length, p_OQ, want_hessian, result);
      break;
    case PrimitiveShape::kEllipsoid:
      query_ellipsoid(primitive.semi_axes, p_OQ, want_hessian, result);
      break;
  }
  result.smooth_gradient = result.gradient;
}

double primitive_signed_distance(const Primitive& primitive, const Vector3d& p_OQ) {
  SdfResult result;
  query_primitive(primitive, p_OQ, HessianMethod::kNone, result);
  return result.distance;
}

double primitive_volume(const Primitive& primitive) {
  constexpr double pi = std::numbers::pi;
  const double r = primitive.radius;
  switch (primitive.shape) {
    case PrimitiveShape::kSphere: return 4.0 / 3.0 * pi * r * r * r;
    case PrimitiveShape::kBox: return primitive.size.prod();
    case PrimitiveShape::kCylinder: return pi * r * r * primitive.length;
    case PrimitiveShape::kCapsule: return pi * r * r * primitive.length + 4.0 / 3.0 * pi * r * r * r;
    case PrimitiveShape::kEllipsoid: return 4.0 / 3.0 * pi * primitive.semi_axes.prod();
  }
  return 0.0;
}

Matrix3d primitive_inertia(const Primitive& primitive, double density) {
  const double mass = density * primitive_volume(primitive);
  const double r = primitive.radius;
  const double length = primitive.length;
  Vector3d diagonal = Vector3d::Zero();
  switch (primitive.shape) {
    case PrimitiveShape::kSphere: diagonal.setConstant(0.4 * mass * r * r); break;
    case PrimitiveShape::kBox: {
      const Vector3d s2 = primitive.size.cwiseProduct(primitive.size);
      diagonal = mass / 12.0 * Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
      break;
    }
    case PrimitiveShape::kCylinder: {
      const double transverse = mass * (3.0 * r * r + length * length) / 12.0;
      diagonal = Vector3d(transverse, transverse, 0.5 * mass * r * r);
      break;
    }
    case PrimitiveShape::kCapsule: {
      // Cylinder plus two hemispheres moved out to the segment ends (parallel-axis theorem).
      constexpr double pi = std::numbers::pi;
      const double cylinder_mass = density * pi * r * r * length;
      const double spheres_mass = density * 4.0 / 3.0 * pi * r * r * r;
      const double transverse =
          cylinder_mass * (3.0 * r * r + length * length) / 12.0 +
          spheres_mass * (0.4 * r * r + 0.25 * length * length + 0.375 * length * r);
      diagonal = Vector3d(transverse, transverse,
                          0.5 * cylinder_mass * r * r + 0.4 * spheres_mass * r * r);
      break;
    }
    case PrimitiveShape::kEllipsoid: {
      const Vector3d a2 = primitive.semi_axes.cwiseProduct(primitive.semi_axes);
      diagonal = mass / 5.0 * Vector3d(a2.y() + a2.z(), a2.x() + a2.z(), a2.x() + a2.y());
      break;
    }
  }
  return diagonal.asDiagonal();
}

Vector3d primitive_half_extents(const Primitive& primitive) {
  const double r = primitive.radius;
  switch (primitive.shape) {
    case PrimitiveShape::kSphere: return Vector3d::Constant(r);
    case PrimitiveShape::kBox: return 0.5 * primitive.size;
    case PrimitiveShape::kCylinder: return Vector3d(r, r, 0.5 * primitive.length);
    case PrimitiveShape::kCapsule: return Vector3d(r, r, 0.5 * primitive.length + r);
    case PrimitiveShape::kEllipsoid: return primitive.semi_axes;
  }
  return Vector3d::Zero();
}

}  // namespace frogger
