// GJK on support mappings against FCL (the oracle): random poses of every pair of shape kinds
// the solver meets — boxes, spheres, cylinders, capsules, convex hulls, and the primitive
// objects (ellipsoid included). Apart: the same distance and witness points that realise it;
// cores overlapping: FCL agrees the shapes collide; round shapes overlapping by less than their
// radius: GJK's exact signed distance matches an analytic oracle.

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "collision/gjk_distance.hpp"

namespace frogger {
namespace {

struct TestShape {
  ConvexSupport support;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  std::shared_ptr<std::vector<Eigen::Vector3d>> vertices;  // keeps kVertices alive
};

TestShape make_shape(int kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> size(0.005, 0.05);
  TestShape s;
  switch (kind) {
    case 0: {
      const Eigen::Vector3d sides(size(rng), size(rng), size(rng));
      s.support = convex_support(Primitive::box(sides));
      s.geometry = std::make_shared<fcl::Boxd>(sides);
      break;
    }
    case 1: {
      const double r = size(rng);
      s.support = convex_support(Primitive::sphere(r));
      s.geometry = std::make_shared<fcl::Sphered>(r);
      break;
    }
    case 2: {
      const double r = size(rng), l = size(rng);
      s.support = convex_support(Primitive::cylinder(r, l));
      s.geometry = std::make_shared<fcl::Cylinderd>(r, l);
      break;
    }
    case 3: {
      const double r = size(rng), l = size(rng);
      s.support = convex_support(Primitive::capsule(r, l));
      s.geometry = std::make_shared<fcl::Capsuled>(r, l);
      break;
    }
    case 4: {
      const Eigen::Vector3d axes(size(rng), size(rng), size(rng));
      s.support = convex_support(Primitive::ellipsoid(axes));
      s.geometry = std::make_shared<fcl::Ellipsoidd>(axes);
      break;
    }
    default: {  // a convex hull: an irregular octahedron, given to FCL with its faces
      const double a = size(rng), b = size(rng), c = size(rng), d = size(rng), e = size(rng), f = size(rng);
      s.vertices = std::make_shared<std::vector<Eigen::Vector3d>>(std::vector<Eigen::Vector3d>{
          {a, 0, 0}, {-b, 0, 0}, {0, c, 0}, {0, -d, 0}, {0, 0, e}, {0, 0, -f}});
      s.support.kind = ConvexSupport::Kind::kVertices;
      s.support.vertices = s.vertices.get();
      auto faces = std::make_shared<std::vector<int>>(std::vector<int>{
          3, 0, 2, 4, 3, 2, 1, 4, 3, 1, 3, 4, 3, 3, 0, 4, 3, 2, 0, 5, 3, 1, 2, 5, 3, 3, 1, 5, 3, 0, 3, 5});
      auto points = std::make_shared<std::vector<Eigen::Vector3d>>(*s.vertices);
      s.geometry = std::make_shared<fcl::Convexd>(points, 8, faces);
      break;
    }
  }
  s.geometry->computeLocalAABB();
  return s;
}

Eigen::Isometry3d random_pose(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

fcl::Transform3d to_fcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = X.linear();
  t.translation() = X.translation();
  return t;
}

// FCL distance of a point to a shape (0 inside): how far a witness point is from its shape.
double point_to_shape(const Eigen::Vector3d& p_W, const TestShape& shape, const Eigen::Isometry3d& X_WG) {
  fcl::Sphered point(1e-12);
  fcl::DistanceRequestd request(true, false, 0.0, 0.0, 1e-10, fcl::GST_INDEP);
  fcl::DistanceResultd result;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.translation() = p_W;
  fcl::distance(&point, to_fcl(X_WP), shape.geometry.get(), to_fcl(X_WG), request, result);
  return std::max(result.min_distance, 0.0);
}

TEST(GjkDistance, MatchesFclOnRandomPairsOfEveryKind) {
  std::mt19937_64 rng(7);
  int separated = 0, overlapping = 0;
  for (int ka = 0; ka < 6; ++ka) {
    for (int kb = 0; kb < 6; ++kb) {
      for (int trial = 0; trial < 60; ++trial) {
        SCOPED_TRACE(testing::Message() << "kinds " << ka << ", " << kb << ", trial " << trial);
        const TestShape a = make_shape(ka, rng), b = make_shape(kb, rng);
        const Eigen::Isometry3d X_WA = random_pose(rng, 0.06), X_WB = random_pose(rng, 0.06);
        const GjkDistance gjk = gjk_distance(a.support, X_WA, b.support, X_WB);

        fcl::DistanceRequestd request(true, false, 0.0, 0.0, 1e-10, fcl::GST_INDEP);
        fcl::DistanceResultd fcl_result;
        fcl::distance(a.geometry.get(), to_fcl(X_WA), b.geometry.get(), to_fcl(X_WB), request, fcl_result);
        fcl::CollisionRequestd collision_request;
        fcl::CollisionResultd collision_result;
        fcl::collide(a.geometry.get(), to_fcl(X_WA), b.geometry.get(), to_fcl(X_WB), collision_request,
                     collision_result);

        if (!gjk.separated_cores) {
          EXPECT_TRUE(collision_result.isCollision());
          ++overlapping;
          continue;
        }
        if (gjk.distance > 1e-6) {
          ++separated;
          EXPECT_FALSE(collision_result.isCollision());
          // FCL's GJK on curved shapes is only accurate to its own tolerance.
          EXPECT_NEAR(gjk.distance, fcl_result.min_distance, 2e-6);
          EXPECT_NEAR((gjk.p_WA - gjk.p_WB).norm(), gjk.distance, 1e-12);
        } else if (gjk.distance < -1e-6) {
          EXPECT_TRUE(collision_result.isCollision());
        }
        EXPECT_NEAR((gjk.p_WA - gjk.p_WB).dot(gjk.normal_W), gjk.distance, 1e-12);
        EXPECT_NEAR(gjk.normal_W.norm(), 1.0, 1e-12);
        if (gjk.distance > 0.0) {  // witness points lie on their shapes
          EXPECT_LT(point_to_shape(gjk.p_WA, a, X_WA), 2e-6);
          EXPECT_LT(point_to_shape(gjk.p_WB, b, X_WB), 2e-6);
        }
      }
    }
  }
  // The poses mix both cases.
  EXPECT_GT(separated, 500);
  EXPECT_GT(overlapping, 100);
}

TEST(GjkDistance, RoundShapesOverlappingWithinTheirRadiusGetTheExactSignedDistance) {
  // Two spheres 3 cm apart with radii 2 cm: −1 cm; a capsule above a box overlapping by 4 mm.
  const ConvexSupport sphere = convex_support(Primitive::sphere(0.02));
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity(), X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.03, 0.0, 0.0);
  GjkDistance d = gjk_distance(sphere, X_WA, sphere, X_WB);
  ASSERT_TRUE(d.separated_cores);
  EXPECT_NEAR(d.distance, -0.01, 1e-12);
  EXPECT_TRUE(d.normal_W.isApprox(-Eigen::Vector3d::UnitX(), 1e-12));  // from B towards A
  EXPECT_TRUE(d.p_WA.isApprox(Eigen::Vector3d(0.02, 0, 0), 1e-12));   // A's deepest point inside B

  const ConvexSupport box = convex_support(Primitive::box(Eigen::Vector3d(0.1, 0.1, 0.02)));
  const ConvexSupport capsule = convex_support(Primitive::capsule(0.01, 0.05));
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // lying flat
  X_WC.translation() = Eigen::Vector3d(0.0, 0.0, 0.016);
  d = gjk_distance(capsule, X_WC, box, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(d.separated_cores);
  EXPECT_NEAR(d.distance, -0.004, 1e-12);
  EXPECT_TRUE(d.normal_W.isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
}

TEST(GjkDistance, DistantAndTouchingCores) {
  const ConvexSupport box = convex_support(Primitive::box(Eigen::Vector3d(0.02, 0.02, 0.02)));
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(3.0, 4.0, 0.0);  // far: 5 m between centres
  GjkDistance d = gjk_distance(box, Eigen::Isometry3d::Identity(), box, X_WB);
  ASSERT_TRUE(d.separated_cores);
  EXPECT_GT(d.distance, 4.9);
  EXPECT_LT(d.iterations, 10);
  X_WB.translation() = Eigen::Vector3d(0.02, 0.0, 0.0);  // face to face, touching
  d = gjk_distance(box, Eigen::Isometry3d::Identity(), box, X_WB);
  EXPECT_FALSE(d.separated_cores);
  d = gjk_distance(box, Eigen::Isometry3d::Identity(), box, Eigen::Isometry3d::Identity());  // coincident
  EXPECT_FALSE(d.separated_cores);
}

}  // namespace
}  // namespace frogger
