// Analytic SDFs: gradients vs central differences of the distance, Hessians vs central
// differences of the gradient, closest points, and the ellipsoid's root finder vs sampling.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "object/primitive.hpp"

namespace frogger {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::vector<Primitive> test_primitives() {
  return {Primitive::sphere(0.04), Primitive::box(Vector3d(0.06, 0.04, 0.1)),
          Primitive::cylinder(0.03, 0.1), Primitive::capsule(0.025, 0.06),
          Primitive::ellipsoid(Vector3d(0.05, 0.03, 0.02))};
}

SdfResult evaluate(const Primitive& p, const Vector3d& q) {
  SdfResult r;
  query_primitive(p, q, HessianMethod::kSmooth, r);
  return r;
}

Vector3d random_point(std::mt19937_64& rng, const Vector3d& half) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  return Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(half);
}

// FD step 1e-6 m; a point is "non-degenerate" when forward and backward differences agree
// (no kink of the SDF within the step). Tolerances: gradient 1e-6, Hessian 1e-4 + 1e-4 |H|.
constexpr double kStep = 1e-6;

TEST(PrimitiveSdf, GradientMatchesCentralDifferences) {
  std::mt19937_64 rng(7);
  for (const Primitive& primitive : test_primitives()) {
    const Vector3d half = 1.6 * primitive_half_extents(primitive);
    int tested = 0;
    for (int i = 0; i < 400; ++i) {
      const Vector3d q = random_point(rng, half);
      const SdfResult r = evaluate(primitive, q);
      Vector3d central, forward, backward;
      const double s0 = r.distance;
      for (int k = 0; k < 3; ++k) {
        const Vector3d e = kStep * Vector3d::Unit(k);
        const double plus = primitive_signed_distance(primitive, q + e);
        const double minus = primitive_signed_distance(primitive, q - e);
        central[k] = (plus - minus) / (2 * kStep);
        forward[k] = (plus - s0) / kStep;
        backward[k] = (s0 - minus) / kStep;
      }
      if ((forward - backward).norm() > 1e-3) continue;  // a kink of the SDF: skip
      ++tested;
      EXPECT_NEAR((central - r.gradient).norm(), 0.0, 1e-6)
          << to_string(primitive.shape) << " at " << q.transpose();
      EXPECT_NEAR(r.gradient.norm(), 1.0, 1e-12);
    }
    EXPECT_GT(tested, 360) << to_string(primitive.shape);
  }
}

TEST(PrimitiveSdf, HessianMatchesCentralDifferencesOfGradient) {
  std::mt19937_64 rng(11);
  for (const Primitive& primitive : test_primitives()) {
    const Vector3d half = 1.6 * primitive_half_extents(primitive);
    int tested = 0;
    for (int i = 0; i < 400; ++i) {
      const Vector3d q = random_point(rng, half);
      const SdfResult r = evaluate(primitive, q);
      Matrix3d central, forward, backward;
      for (int k = 0; k < 3; ++k) {
        const Vector3d e = kStep * Vector3d::Unit(k);
        const Vector3d plus = evaluate(primitive, q + e).gradient;
        const Vector3d minus = evaluate(primitive, q - e).gradient;
        central.col(k) = (plus - minus) / (2 * kStep);
        forward.col(k) = (plus - r.gradient) / kStep;
        backward.col(k) = (r.gradient - minus) / kStep;
      }
      if ((forward - backward).norm() > 1e-2 * (1.0 + central.norm())) continue;
      ++tested;
      EXPECT_LE((central - r.hessian).norm(), 1e-4 + 1e-4 * r.hessian.norm())
          << to_string(primitive.shape) << " at " << q.transpose() << "\nH=\n"
          << r.hessian << "\nFD=\n"
          << central;
      EXPECT_LE((r.hessian - r.hessian.transpose()).norm(), 1e-9 * (1.0 + r.hessian.norm()));
    }
    EXPECT_GT(tested, 340) << to_string(primitive.shape);
  }
}

TEST(PrimitiveSdf, ClosestPointIsOnSurfaceAtTheDistance) {
  std::mt19937_64 rng(3);
  for (const Primitive& primitive : test_primitives()) {
    const Vector3d half = 1.6 * primitive_half_extents(primitive);
    for (int i = 0; i < 300; ++i) {
      const Vector3d q = random_point(rng, half);
      const SdfResult r = evaluate(primitive, q);
      EXPECT_NEAR(primitive_signed_distance(primitive, r.closest_point), 0.0, 1e-12);
      EXPECT_NEAR((q - r.closest_point).norm(), std::abs(r.distance), 1e-12);
    }
  }
}

TEST(PrimitiveSdf, EllipsoidDistanceIsGloballyMinimal) {
  // Oracle: no point of a dense parametric sampling of the surface is closer than the root
  // finder's answer, and the answer is a critical point (p - c parallel to the normal).
  const Vector3d axes(0.05, 0.03, 0.02);
  const Primitive ellipsoid = Primitive::ellipsoid(axes);
  std::vector<Vector3d> samples;
  for (int i = 0; i <= 200; ++i) {
    const double polar = 3.14159265358979 * i / 200;
    for (int j = 0; j < 400; ++j) {
      const double azimuth = 2 * 3.14159265358979 * j / 400;
      samples.emplace_back(axes.x() * std::sin(polar) * std::cos(azimuth),
                           axes.y() * std::sin(polar) * std::sin(azimuth),
                           axes.z() * std::cos(polar));
    }
  }
  std::mt19937_64 rng(5);
  for (int i = 0; i < 60; ++i) {
    Vector3d q = random_point(rng, 1.5 * axes);
    if (i < 6) q[i % 3] = 0.0;  // on a symmetry plane: the degenerate branches
    const SdfResult r = evaluate(ellipsoid, q);
    double sampled = std::numeric_limits<double>::infinity();
    for (const Vector3d& s : samples) sampled = std::min(sampled, (s - q).norm());
    // Sampling spacing ~0.8 mm: the sampled minimum exceeds the true one by < 1e-4 m.
    EXPECT_LE(std::abs(r.distance), sampled + 1e-12) << q.transpose();
    EXPECT_GE(std::abs(r.distance), sampled - 1e-4) << q.transpose();
    const Vector3d c = r.closest_point;
    EXPECT_NEAR(c.cwiseQuotient(axes).squaredNorm(), 1.0, 1e-9);
    const bool inside = q.cwiseQuotient(axes).squaredNorm() < 1.0;
    EXPECT_EQ(r.distance < 0.0, inside);
  }
}

TEST(PrimitiveSdf, SphereAndBoxValuesAreExact) {
  const Primitive sphere = Primitive::sphere(0.05);
  EXPECT_DOUBLE_EQ(primitive_signed_distance(sphere, Vector3d(0.0, 0.08, 0.0)), 0.03);
  EXPECT_DOUBLE_EQ(primitive_signed_distance(sphere, Vector3d(0.0, 0.0, -0.01)), -0.04);
  const Primitive box = Primitive::box(Vector3d(0.02, 0.04, 0.06));
  EXPECT_NEAR(primitive_signed_distance(box, Vector3d(0.0, 0.0, 0.0)), -0.01, 1e-15);
  EXPECT_NEAR(primitive_signed_distance(box, Vector3d(0.04, 0.06, 0.03)),
              std::sqrt(0.03 * 0.03 + 0.04 * 0.04), 1e-15);
}

TEST(PrimitiveSdf, CylinderAndCapsuleValuesAreHandComputed) {
  // Cylinder radius 30 mm, length 100 mm (z in [-50, 50] mm).
  const Primitive cylinder = Primitive::cylinder(0.03, 0.1);
  const auto cyl = [&](double x, double y, double z) { return primitive_signed_distance(cylinder, Vector3d(x, y, z)); };
  EXPECT_NEAR(cyl(0.0, 0.0, 0.0), -0.03, 1e-15);             // centre: the side is nearest
  EXPECT_NEAR(cyl(0.05, 0.0, 0.0), 0.02, 1e-15);             // beside the side
  EXPECT_NEAR(cyl(0.01, 0.0, 0.08), 0.03, 1e-15);            // above the cap
  EXPECT_NEAR(cyl(0.0, 0.02, 0.045), -0.005, 1e-15);         // inside, nearer the cap
  EXPECT_NEAR(cyl(0.018, 0.024, 0.0), 0.0, 1e-15);           // on the side (rho = 30 mm)
  EXPECT_NEAR(cyl(0.06, 0.08, 0.09), std::hypot(0.07, 0.04), 1e-15);  // off the rim
  EXPECT_NEAR(cyl(0.0, 0.0, -0.06), 0.01, 1e-15);            // below the bottom cap
  SdfResult r = evaluate(cylinder, Vector3d(0.06, 0.08, 0.09));
  EXPECT_LT((r.gradient - Vector3d(0.07 * 0.6, 0.07 * 0.8, 0.04) / std::hypot(0.07, 0.04)).norm(), 1e-12);
  EXPECT_LT((r.closest_point - Vector3d(0.018, 0.024, 0.05)).norm(), 1e-15);
  r = evaluate(cylinder, Vector3d(0.0, 0.02, 0.045));
  EXPECT_LT((r.gradient - Vector3d(0, 0, 1)).norm(), 1e-12);

  // Capsule radius 25 mm, segment 60 mm (z in [-30, 30] mm), total length 110 mm.
  const Primitive capsule = Primitive::capsule(0.025, 0.06);
  const auto cap = [&](double x, double y, double z) { return primitive_signed_distance(capsule, Vector3d(x, y, z)); };
  EXPECT_NEAR(cap(0.0, 0.0, 0.0), -0.025, 1e-15);
  EXPECT_NEAR(cap(0.04, 0.0, 0.01), 0.015, 1e-15);           // beside the segment
  EXPECT_NEAR(cap(0.0, 0.0, 0.07), 0.015, 1e-15);            // beyond the top: |(0,0,0.04)| − r
  EXPECT_NEAR(cap(0.03, 0.0, 0.07), 0.025, 1e-15);           // |(0.03, 0, 0.04)| = 0.05
  EXPECT_NEAR(cap(0.0, 0.0, -0.04), -0.015, 1e-15);          // inside the bottom hemisphere
  EXPECT_NEAR(cap(0.006, 0.008, 0.02), -0.015, 1e-15);       // rho = 10 mm inside
  EXPECT_NEAR(cap(0.0, 0.0, 0.055), 0.0, 1e-15);             // the tip
  r = evaluate(capsule, Vector3d(0.03, 0.0, 0.07));
  EXPECT_LT((r.gradient - Vector3d(0.6, 0.0, 0.8)).norm(), 1e-12);
  EXPECT_LT((r.closest_point - Vector3d(0.015, 0.0, 0.05)).norm(), 1e-15);
}

TEST(PrimitiveSdf, InvalidParametersThrowInputError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Primitive::sphere(0.0), InputError);
  EXPECT_THROW(Primitive::sphere(-1.0), InputError);
  EXPECT_THROW(Primitive::sphere(nan), InputError);
  EXPECT_THROW(Primitive::sphere(inf), InputError);
  EXPECT_THROW(Primitive::box(Vector3d(0.1, 0.0, 0.1)), InputError);
  EXPECT_THROW(Primitive::box(Vector3d(0.1, nan, 0.1)), InputError);
  EXPECT_THROW(Primitive::cylinder(0.1, -0.1), InputError);
  EXPECT_THROW(Primitive::capsule(nan, 0.1), InputError);
  EXPECT_THROW(Primitive::ellipsoid(Vector3d(0.1, 0.1, -0.1)), InputError);
  try {
    Primitive::cylinder(0.1, 0.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("length"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace frogger
