// Mesh SDF against independent oracles: brute-force distance (BVH), the analytic SDF of finely
// meshed primitives (distance within the discretization bound), the exact winding number
// (sign on and very near the surface, at faces, edges and vertices), and finite differences
// of the gradient fields and the smooth Hessian.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "object/closest_point_triangle.hpp"
#include "object/object_model.hpp"
#include "object/winding_number.hpp"
#include "object/primitive_mesh.hpp"
#include "test_helpers.hpp"

namespace frogger {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kFineEdge = 0.0025;  // "finely meshed": 2.5 mm edges, 5k-20k triangles

struct MeshedPrimitive {
  Primitive primitive;
  std::shared_ptr<const ObjectModel> model;
  double bound;  // discretization bound [m], see discretization_bound()
};

// Discretization bound: the largest |analytic SDF| over the mesh surface, sampled at 28
// barycentric points per triangle (vertices, edges, interior), times 1.25 for the unsampled
// parts. Vertices lie on the true surface, so this is the mesh-to-surface Hausdorff distance
// (up to the sampling); for the exactly meshed box it is zero.
double discretization_bound(const Primitive& primitive, const TriangleMesh& mesh) {
  double worst = 0.0;
  constexpr int kSteps = 6;
  for (const Eigen::Vector3i& f : mesh.faces) {
    for (int i = 0; i <= kSteps; ++i) {
      for (int j = 0; i + j <= kSteps; ++j) {
        const double u = static_cast<double>(i) / kSteps;
        const double v = static_cast<double>(j) / kSteps;
        const Vector3d p = (1 - u - v) * mesh.vertices[f[0]] + u * mesh.vertices[f[1]] +
                           v * mesh.vertices[f[2]];
        worst = std::max(worst, std::abs(primitive_signed_distance(primitive, p)));
      }
    }
  }
  return 1.25 * worst;
}

const std::vector<MeshedPrimitive>& meshed_primitives() {
  static const std::vector<MeshedPrimitive> all = [] {
    std::vector<MeshedPrimitive> result;
    for (const Primitive& p :
         {Primitive::sphere(0.035), Primitive::box(Vector3d(0.06, 0.05, 0.09)),
          Primitive::cylinder(0.03, 0.1), Primitive::capsule(0.025, 0.06),
          Primitive::ellipsoid(Vector3d(0.045, 0.03, 0.025))}) {
      TriangleMesh mesh = tessellate(p, kFineEdge);
      const double bound = discretization_bound(p, mesh);
      result.push_back({p, ObjectModel::from_mesh(std::move(mesh), to_string(p.shape)), bound});
    }
    return result;
  }();
  return all;
}

// The test oracles themselves on hand-computed values, then the engine's kernels against them.
TEST(MeshOracles, HandComputedClosestPointsAndSolidAngles) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const auto closest = [&](const Vector3d& q) { return test::oracle_closest_point_on_triangle(q, a, b, c); };
  EXPECT_LT((closest(Vector3d(0.2, 0.2, 1.0)) - Vector3d(0.2, 0.2, 0.0)).norm(), 1e-15);  // face
  EXPECT_LT((closest(Vector3d(2.0, -1.0, 0.5)) - b).norm(), 1e-15);                       // vertex
  EXPECT_LT((closest(Vector3d(1.0, 1.0, -2.0)) - Vector3d(0.5, 0.5, 0.0)).norm(), 1e-15);  // hypotenuse
  EXPECT_LT((closest(Vector3d(-1.0, 0.25, 3.0)) - Vector3d(0.0, 0.25, 0.0)).norm(), 1e-15);  // leg
  // The first octant's triangle seen from the origin covers 1/8 of the sphere: 4π/8.
  const Vector3d x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_NEAR(test::oracle_triangle_solid_angle(Vector3d::Zero(), x, y, z), M_PI / 2, 1e-14);
  EXPECT_NEAR(test::oracle_triangle_solid_angle(Vector3d::Zero(), x, z, y), -M_PI / 2, 1e-14);
  // A small triangle far away: area · cos / r².
  const double far = test::oracle_triangle_solid_angle(Vector3d(0, 0, -100), Vector3d(0, 0, 0),
                                                       Vector3d(1, 0, 0), Vector3d(0, 1, 0));
  EXPECT_NEAR(far, 0.5 / (100.0 * 100.0), 1e-7);
}

TEST(MeshOracles, EngineKernelsMatchTheIndependentOracles) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 5000; ++trial) {
    const Vector3d a = test::random_point(rng, Vector3d::Constant(1.0));
    const Vector3d b = test::random_point(rng, Vector3d::Constant(1.0));
    const Vector3d c = test::random_point(rng, Vector3d::Constant(1.0));
    const Vector3d q = test::random_point(rng, Vector3d::Constant(2.0));
    const Vector3d expected = test::oracle_closest_point_on_triangle(q, a, b, c);
    EXPECT_LT((closest_point_on_triangle(q, a, b, c).point - expected).norm(), 1e-12) << "trial " << trial;
    EXPECT_NEAR(triangle_solid_angle(q, a, b, c), test::oracle_triangle_solid_angle(q, a, b, c), 1e-9)
        << "trial " << trial;
  }
}

TEST(MeshSdf, FinelyMeshedPrimitivesAreWatertight) {
  for (const MeshedPrimitive& m : meshed_primitives()) {
    EXPECT_TRUE(m.model->report().watertight) << m.model->name();
    EXPECT_EQ(m.model->report().degenerate_triangles_removed, 0u) << m.model->name();
    EXPECT_TRUE(m.model->report().warnings.empty()) << m.model->name();
    EXPECT_GT(m.model->report().triangle_count, 4000u) << m.model->name();
  }
}

TEST(MeshSdf, BvhDistanceEqualsBruteForce) {
  std::mt19937_64 rng(1);
  for (const MeshedPrimitive& m : meshed_primitives()) {
    const Vector3d half = 2.0 * primitive_half_extents(m.primitive);
    for (int i = 0; i < 60; ++i) {
      const Vector3d q = test::random_point(rng, half);
      EXPECT_NEAR(std::abs(m.model->signed_distance(q)),
                  test::brute_force_distance(m.model->mesh(), q), 1e-14)
          << m.model->name() << " at " << q.transpose();
    }
  }
}

TEST(MeshSdf, MatchesAnalyticSdfWithinDiscretizationBound) {
  // |s_mesh - s_true| <= 1e-6 m + bound; sign exact wherever |s_true| exceeds that.
  std::mt19937_64 rng(2);
  for (const MeshedPrimitive& m : meshed_primitives()) {
    const Vector3d half = 1.5 * primitive_half_extents(m.primitive);
    const double tolerance = 1e-6 + m.bound;
    EXPECT_LT(m.bound, 2e-4) << m.model->name();
    for (int i = 0; i < 500; ++i) {
      const Vector3d q = test::random_point(rng, half);
      const double truth = primitive_signed_distance(m.primitive, q);
      const double mesh = m.model->signed_distance(q);
      EXPECT_NEAR(mesh, truth, tolerance) << m.model->name() << " at " << q.transpose();
      if (std::abs(truth) > tolerance) {
        EXPECT_EQ(mesh < 0.0, truth < 0.0) << m.model->name() << " at " << q.transpose();
      }
    }
  }
}

// Points on faces, edge midpoints and vertices, pushed 1e-7 .. 1e-4 m along +/- the local
// normal (face normal, mean of the two face normals, vertex pseudonormal) and in random
// directions; the exact winding number decides inside.
TEST(MeshSdf, SignIsRightOnAndVeryNearTheSurface) {
  std::mt19937_64 rng(3);
  const std::vector<double> offsets{1e-7, 1e-6, 1e-5, 1e-4};
  const auto cup = ObjectModel::from_mesh(make_cup_mesh(0.04, 0.1, 0.004, 0.006, 0.004), "cup");
  std::vector<std::shared_ptr<const ObjectModel>> models{cup};
  for (const MeshedPrimitive& m : meshed_primitives()) models.push_back(m.model);
  for (const auto& model : models) {
    const TriangleMesh& mesh = model->mesh();
    const MeshDistanceField& field = *model->mesh_field();
    int checked = 0;
    for (int trial = 0; trial < 12; ++trial) {
      const std::size_t f = std::uniform_int_distribution<std::size_t>(0, mesh.faces.size() - 1)(rng);
      const Eigen::Vector3i& face = mesh.faces[f];
      const Vector3d& a = mesh.vertices[face[0]];
      const Vector3d& b = mesh.vertices[face[1]];
      const Vector3d& c = mesh.vertices[face[2]];
      const Vector3d n_face = field.face_normals()[f];
      std::vector<std::pair<Vector3d, Vector3d>> sites;  // (surface point, normal)
      sites.emplace_back((a + b + c) / 3.0, n_face);
      sites.emplace_back(a, field.vertex_normals()[face[0]]);
      // Edge midpoint: the normal of the neighbour across edge (a, b) joins in.
      for (std::size_t g = 0; g < mesh.faces.size(); ++g) {
        const Eigen::Vector3i& other = mesh.faces[g];
        const bool shares = g != f && (other.array() == face[0]).any() && (other.array() == face[1]).any();
        if (shares) sites.emplace_back(0.5 * (a + b), (n_face + field.face_normals()[g]).normalized());
      }
      for (const auto& [point, normal] : sites) {
        EXPECT_NEAR(model->signed_distance(point), 0.0, 1e-15) << model->name();
        for (double offset : offsets) {
          for (const Vector3d& direction : {normal, Vector3d(-normal), test::random_direction(rng)}) {
            const Vector3d q = point + offset * direction;
            const double winding = test::brute_force_winding_number(mesh, q);
            if (std::abs(winding - 0.5) < 0.25) continue;  // exactly on the surface (tangent move)
            const double s = model->signed_distance(q);
            EXPECT_EQ(s < 0.0, winding > 0.5)
                << model->name() << " offset " << offset << " s " << s << " w " << winding;
            ++checked;
          }
        }
      }
    }
    EXPECT_GT(checked, 240) << model->name();
  }
}

TEST(MeshSdf, SignIsRightNearTrueBoxEdgesAndCorners) {
  // The box mesh is exact, so the analytic sign is the truth even 1e-7 m from an edge.
  const MeshedPrimitive& box = meshed_primitives()[1];
  const Vector3d half = 0.5 * box.primitive.size;
  std::mt19937_64 rng(4);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Vector3d site = test::random_point(rng, half);
    const int free_axis = trial % 4;  // 0..2: on an edge along that axis; 3: a corner
    for (int k = 0; k < 3; ++k) {
      if (k != free_axis) site[k] = (site[k] < 0 ? -1.0 : 1.0) * half[k];
    }
    for (double offset : {1e-7, 1e-6, 1e-5, 1e-4}) {
      const Vector3d q = site + offset * test::random_direction(rng);
      const double truth = primitive_signed_distance(box.primitive, q);
      if (std::abs(truth) < 1e-12) continue;
      const double s = box.model->signed_distance(q);
      EXPECT_EQ(s < 0.0, truth < 0.0) << q.transpose();
      EXPECT_NEAR(s, truth, 1e-12);
      ++checked;
    }
  }
  EXPECT_GT(checked, 1100);
}

TEST(MeshSdf, GradientMatchesFiniteDifferencesAwayFromTheSurface) {
  std::mt19937_64 rng(5);
  const MeshedPrimitive& sphere = meshed_primitives()[0];
  constexpr double h = 1e-7;
  int tested = 0;
  for (int i = 0; i < 300; ++i) {
    const Vector3d q = test::random_point(rng, Vector3d::Constant(0.06));
    SdfResult r;
    sphere.model->query(q, {HessianMethod::kNone, nullptr}, r);
    if (std::abs(r.distance) < 1e-4) continue;
    Vector3d central, forward;
    for (int k = 0; k < 3; ++k) {
      const double plus = sphere.model->signed_distance(q + h * Vector3d::Unit(k));
      const double minus = sphere.model->signed_distance(q - h * Vector3d::Unit(k));
      central[k] = (plus - minus) / (2 * h);
      forward[k] = (plus - r.distance) / h;
    }
    if ((central - forward).norm() > 1e-3) continue;  // kink (medial axis)
    ++tested;
    EXPECT_NEAR((central - r.gradient).norm(), 0.0, 1e-6) << q.transpose();
    EXPECT_NEAR(r.gradient.norm(), 1.0, 1e-12);
  }
  EXPECT_GT(tested, 250);
}

// The smooth pair: Jacobian of smooth_gradient by central differences (h = 1e-7 m) equals the
// returned Hessian to 1e-5 + 1e-5 |H| wherever the closest feature does not change within
// the step.
TEST(MeshSdf, SmoothGradientAndHessianAreConsistent) {
  std::mt19937_64 rng(6);
  const auto cup = ObjectModel::from_mesh(make_cup_mesh(0.04, 0.1, 0.004, 0.006, 0.004), "cup");
  for (const auto& model : {meshed_primitives()[0].model, meshed_primitives()[4].model, cup}) {
    const TriangleMesh& mesh = model->mesh();
    constexpr double h = 1e-7;
    int tested = 0;
    for (int i = 0; i < 300; ++i) {
      // Near the surface: a random vertex pushed up to 3 mm in a random direction.
      const std::size_t v = std::uniform_int_distribution<std::size_t>(0, mesh.vertices.size() - 1)(rng);
      const Vector3d q = mesh.vertices[v] + 0.003 * std::uniform_real_distribution<double>(0, 1)(rng) *
                                                test::random_direction(rng);
      SdfResult r;
      model->query(q, {}, r);
      Matrix3d central, forward, backward;
      bool same_triangle = true;
      for (int k = 0; k < 3; ++k) {
        SdfResult plus, minus;
        model->query(q + h * Vector3d::Unit(k), {}, plus);
        model->query(q - h * Vector3d::Unit(k), {}, minus);
        same_triangle = same_triangle && plus.triangle == r.triangle && minus.triangle == r.triangle;
        central.col(k) = (plus.smooth_gradient - minus.smooth_gradient) / (2 * h);
        forward.col(k) = (plus.smooth_gradient - r.smooth_gradient) / h;
        backward.col(k) = (r.smooth_gradient - minus.smooth_gradient) / h;
      }
      // Skip kinks: a change of closest triangle, or of feature (face/edge/vertex) within it,
      // shows as forward and backward differences that disagree.
      if (!same_triangle || (forward - backward).norm() > 1e-3 * (1.0 + central.norm())) continue;
      ++tested;
      EXPECT_NEAR(r.smooth_gradient.norm(), 1.0, 1e-12);
      EXPECT_LE((central - r.hessian).norm(), 1e-5 + 1e-5 * r.hessian.norm())
          << model->name() << " at " << q.transpose() << "\nH=\n" << r.hessian << "\nFD=\n" << central;
    }
    EXPECT_GT(tested, 200) << model->name();
  }
}

TEST(MeshSdf, SmoothHessianApproximatesSphereCurvatureOnTheSurface) {
  // On the surface of a sphere of radius r the SDF Hessian is (I - n n^T) / r.
  const MeshedPrimitive& sphere = meshed_primitives()[0];
  const double radius = sphere.primitive.radius;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100; ++i) {
    const Vector3d n = test::random_direction(rng);
    SdfResult r;
    sphere.model->query(radius * n, {}, r);
    const Matrix3d expected = (Matrix3d::Identity() - n * n.transpose()) / radius;
    EXPECT_LE((r.hessian - expected).norm(), 0.1 * expected.norm()) << n.transpose();
    EXPECT_GT(r.smooth_gradient.dot(n), 0.999);
  }
}

TEST(MeshSdf, PaperHessianIsDeterministicForAFixedSeed) {
  const auto& model = meshed_primitives()[4].model;
  const Vector3d q(0.046, 0.001, 0.002);
  SdfQueryOptions options;
  options.hessian = HessianMethod::kPaper;
  std::mt19937_64 first(42), second(42), other(43);
  SdfResult a, b, c;
  options.rng = &first;
  model->query(q, options, a);
  options.rng = &second;
  model->query(q, options, b);
  options.rng = &other;
  model->query(q, options, c);
  EXPECT_EQ(a.hessian, b.hessian);
  EXPECT_NE(a.hessian, c.hessian);
  EXPECT_LE((a.hessian - a.hessian.transpose()).norm(), 1e-12 * a.hessian.norm());
  EXPECT_TRUE(a.hessian.allFinite());
  EXPECT_GT(a.hessian.norm(), 0.0);
  options.rng = nullptr;
  EXPECT_THROW(model->query(q, options, a), InputError);
}

// The far-field dipoles are first order: 0.05 absolute is ample for the inside test (|w| >= 0.5).
TEST(MeshSdf, HierarchicalWindingNumberMatchesExactSum) {
  std::mt19937_64 rng(8);
  const auto cup = ObjectModel::from_mesh(make_cup_mesh(0.04, 0.1, 0.004, 0.006, 0.004), "cup");
  const MeshDistanceField& field = *cup->mesh_field();
  for (int i = 0; i < 200; ++i) {
    const Vector3d q = Vector3d(0, 0, 0.05) + test::random_point(rng, Vector3d(0.06, 0.06, 0.07));
    const double exact = field.winding_field().evaluate_exact(q);
    EXPECT_NEAR(field.winding_number(q), exact, 0.05) << q.transpose();
    EXPECT_NEAR(exact, test::brute_force_winding_number(cup->mesh(), q), 1e-9);
  }
}

TEST(MeshSdf, MeshWithHolesLoadsWithWarningAndSensibleSign) {
  // A sphere with a few triangles cut out around its top pole.
  TriangleMesh mesh = tessellate(Primitive::sphere(0.035), 0.003);
  std::vector<Eigen::Vector3i> kept;
  for (const Eigen::Vector3i& f : mesh.faces) {
    if (mesh.vertices[f[0]].z() < 0.034) kept.push_back(f);
  }
  ASSERT_LT(kept.size(), mesh.faces.size());
  mesh.faces = kept;
  const auto model = ObjectModel::from_mesh(mesh, "holed sphere");
  EXPECT_FALSE(model->report().watertight);
  EXPECT_GT(model->report().boundary_edges, 0u);
  ASSERT_FALSE(model->report().warnings.empty());
  EXPECT_NE(model->report().warnings.front().find("not watertight"), std::string::npos);
  EXPECT_LT(model->signed_distance(Vector3d::Zero()), -0.03);
  EXPECT_GT(model->signed_distance(Vector3d(0.1, 0.0, 0.0)), 0.06);
  std::mt19937_64 rng(9);
  for (int i = 0; i < 200; ++i) {
    Vector3d n = test::random_direction(rng);
    if (n.z() > 0.8) continue;  // away from the hole
    EXPECT_LT(model->signed_distance(0.033 * n), 0.0) << n.transpose();
    EXPECT_GT(model->signed_distance(0.037 * n), 0.0) << n.transpose();
  }
}

}  // namespace
// Found by tests/fuzz/fuzz_mesh_loader.cpp: a binary STL whose triangles mix edges of 1e14 m
// and 1e-17 m. A sliver survives cleaning and its barycentric Gram matrix cannot be inverted;
// the smooth Hessian at the bounding box centre was inf/NaN. It must stay finite.
TEST(MeshSdf, SmoothHessianStaysFiniteOnSliverTriangles) {
  const double corners[4][9] = {
      {0.0, 0.0, 1.807675018979014e-43, -151732604633088.0, 6.713200553040901e-41, 0.0,
       2.3314581873174617e-17, 2.620428128287408e-43, 0.0},
      {-3.76158192263132e-37, 5.629873525852957e-39, 0.0, 0.0, 0.0, 2.3314581873174617e-17,
       2.620428128287408e-43, 1.5407439555097887e-33, 0.0},
      {0.0, 0.0, -134217728.0, 5.629516194744554e-39, 2.3314581873174617e-17,
       2.620428128287408e-43, 0.0, 0.0, 0.0},
      {5.62951479344609e-39, -134217728.0, 9.486605632081721e-39, 0.0, 2.3314581873174617e-17,
       2.3314679480486898e-17, 2.3314679480486898e-17, 107375064.0, 0.049804914742708206}};
  TriangleMesh soup;
  for (const auto& triangle : corners) {
    const int first = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) {
      soup.vertices.emplace_back(triangle[3 * k], triangle[3 * k + 1], triangle[3 * k + 2]);
    }
    soup.faces.emplace_back(first, first + 1, first + 2);
  }
  const auto model = ObjectModel::from_mesh(soup, "slivers");
  const AxisAlignedBox& box = model->bounding_box();
  SdfResult result;
  model->query(0.5 * (box.lower + box.upper), SdfQueryOptions{}, result);
  EXPECT_TRUE(std::isfinite(result.distance));
  EXPECT_TRUE(result.gradient.allFinite());
  EXPECT_TRUE(result.hessian.allFinite()) << result.hessian;
}

}  // namespace frogger
