// SignGrid (the precomputed winding-number sign of meshes with holes) against its oracles: the
// hierarchical winding number it replaces and the exact solid-angle sum, on random points of
// holed and open meshes (and a raw YCB scan when ../shared is present); the signed distance with
// and without the grid bit for bit; the memory cap; undecided answers outside the box and for
// NaN; bad settings.

#include <gtest/gtest.h>

#include "documented_skip.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "object/distance_lower_bound.hpp"
#include "object/mesh_cleaning.hpp"
#include "object/mesh_distance_field.hpp"
#include "object/object_model.hpp"
#include "object/primitive_mesh.hpp"
#include "object/sign_grid.hpp"
#include "test_helpers.hpp"

namespace frogger {
namespace {

using Eigen::Vector3d;

// A sphere whose triangles above `cut_z` are removed: a hole of the given height.
TriangleMesh holed_sphere(double radius, double cut_z) {
  TriangleMesh mesh = tessellate(Primitive::sphere(radius), 0.004);
  std::vector<Eigen::Vector3i> kept;
  for (const Eigen::Vector3i& f : mesh.faces) {
    if (mesh.vertices[f[0]].z() < cut_z && mesh.vertices[f[1]].z() < cut_z && mesh.vertices[f[2]].z() < cut_z) {
      kept.push_back(f);
    }
  }
  mesh.faces = kept;
  return mesh;
}

// The cleaned mesh, as ObjectModel would preprocess it.
TriangleMesh cleaned(TriangleMesh mesh) {
  MeshReport report;
  clean_mesh(mesh, "test mesh", report);
  return mesh;
}

struct Agreement {
  int decided = 0;
  int agree_hierarchical = 0;
  int compared_exact = 0;
  int agree_exact = 0;
};

// Random points in the grid's box, plus points near the surface; every decided answer is
// compared with the sign of the hierarchical and (away from |w| = 1/2) the exact winding number.
Agreement compare_on_random_points(const MeshDistanceField& field, int count, std::uint64_t seed) {
  const SignGrid& grid = *field.sign_grid();
  const Vector3d size = grid.cell_size() * grid.cells().cast<double>();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Agreement result;
  for (int i = 0; i < count; ++i) {
    Vector3d q;
    if (i % 2 == 0) {
      q = grid.lower() + size.cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
    } else {
      // Near the surface: a vertex moved by up to 3 cells along a random direction.
      const auto& vertices = field.mesh().vertices;
      const auto v = static_cast<std::size_t>(unit(rng) * static_cast<double>(vertices.size())) % vertices.size();
      q = vertices[v] + 3.0 * grid.cell_size() * unit(rng) * test::random_direction(rng);
    }
    const int s = grid.sign(q);
    if (s == 0) continue;
    ++result.decided;
    const double w = std::abs(field.winding_field().evaluate(q));
    result.agree_hierarchical += (s < 0) == (w >= 0.5);
    const double exact = std::abs(field.winding_field().evaluate_exact(q));
    if (std::abs(exact - 0.5) > 0.05) {
      ++result.compared_exact;
      result.agree_exact += (s < 0) == (exact >= 0.5);
    }
  }
  return result;
}

TEST(SignGrid, AgreesWithTheWindingNumberOnHoledAndOpenMeshes) {
  struct Case {
    std::string name;
    TriangleMesh mesh;
  };
  std::vector<Case> cases;
  cases.push_back({"sphere, small hole", holed_sphere(0.035, 0.03)});
  cases.push_back({"sphere, large hole", holed_sphere(0.035, 0.0)});  // an open hemisphere bowl
  cases.push_back({"cup", make_cup_mesh(0.04, 0.1, 0.004, 0.006, 0.004)});
  std::uint64_t seed = 1;
  for (Case& c : cases) {
    const MeshDistanceField field(cleaned(std::move(c.mesh)), /*watertight=*/false, MeshDistanceField::SignGridUse::kAlways);
    ASSERT_NE(field.sign_grid(), nullptr) << c.name;
    const Agreement a = compare_on_random_points(field, 1200, seed++);
    EXPECT_GT(a.decided, 300) << c.name;
    EXPECT_EQ(a.agree_hierarchical, a.decided) << c.name;
    EXPECT_GT(a.compared_exact, 270) << c.name;
    EXPECT_EQ(a.agree_exact, a.compared_exact) << c.name;
    EXPECT_GT(field.sign_grid()->decided_fraction(), 0.5) << c.name;
  }
}

TEST(SignGrid, SignedDistanceIsBitIdenticalWithAndWithoutTheGrid) {
  const TriangleMesh mesh = cleaned(holed_sphere(0.035, 0.02));
  const MeshDistanceField with_grid(mesh, false, MeshDistanceField::SignGridUse::kAlways);
  const MeshDistanceField without(mesh, false, MeshDistanceField::SignGridUse::kNever);
  ASSERT_NE(with_grid.sign_grid(), nullptr);
  EXPECT_EQ(without.sign_grid(), nullptr);
  EXPECT_GT(with_grid.memory_bytes(), without.memory_bytes());
  std::mt19937_64 rng(3);
  int inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vector3d q = test::random_point(rng, Vector3d::Constant(0.06));
    const double a = with_grid.signed_distance(q);
    EXPECT_EQ(a, without.signed_distance(q)) << q.transpose();
    inside += a < 0.0;
  }
  EXPECT_GT(inside, 100);
}

TEST(SignGrid, WatertightMeshesHaveNoGrid) {
  const MeshDistanceField field(tessellate(Primitive::sphere(0.03), 0.005), true);
  EXPECT_EQ(field.sign_grid(), nullptr);
}

TEST(SignGrid, MemoryIsCappedAndOutsidePointsAreUndecided) {
  const TriangleMesh mesh = cleaned(holed_sphere(0.035, 0.02));
  const TriangleBvh bvh(mesh);
  const WindingNumberField winding(bvh);
  for (const int cells : {16, 64}) {
    SignGridSettings settings;
    settings.max_cells_per_axis = cells;
    const SignGrid grid(bvh, winding, settings);
    EXPECT_LE(grid.cells().maxCoeff(), cells);
    EXPECT_EQ(grid.cells().maxCoeff(), cells);  // the sphere is as long in x, y and z
    EXPECT_LE(grid.memory_bytes(), sizeof(SignGrid) + static_cast<std::size_t>(cells * cells * cells));
    EXPECT_EQ(grid.sign(Vector3d::Zero()), -1);  // the centre is deep inside
    EXPECT_EQ(grid.sign(Vector3d(1.0, 0.0, 0.0)), 0);
    EXPECT_EQ(grid.sign(grid.lower() - Vector3d::Constant(1e-9)), 0);
    EXPECT_EQ(grid.sign(Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())), 0);
    EXPECT_EQ(grid.sign(Vector3d(std::numeric_limits<double>::infinity(), 0.0, 0.0)), 0);
    EXPECT_GT(grid.build_closest_queries(), 0u);
    EXPECT_GT(grid.build_winding_evaluations(), 0u);
    // The box covers the sphere with padding on every side.
    EXPECT_LT(grid.lower().maxCoeff(), -0.035);
  }
}

TEST(SignGrid, BadSettingsAreRefusedByName) {
  const TriangleMesh mesh = cleaned(holed_sphere(0.035, 0.02));
  const TriangleBvh bvh(mesh);
  const WindingNumberField winding(bvh);
  const auto refused = [&](SignGridSettings settings, const std::string& field) {
    try {
      const SignGrid grid(bvh, winding, settings);
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SignGridSettings s;
  s.max_cells_per_axis = 4;
  refused(s, "max_cells_per_axis");
  s = {};
  s.max_cells_per_axis = 1024;
  refused(s, "max_cells_per_axis");
  s = {};
  s.block_cells = 3;
  refused(s, "block_cells");
  s = {};
  s.margin = 0.5;
  refused(s, "margin");
  s = {};
  s.padding_fraction = std::numeric_limits<double>::quiet_NaN();
  refused(s, "padding_fraction");
}

// distance_proven_at_least against brute force: whenever it answers true, every triangle is at
// least `bound` away and the field's signed distance is at least the bound; it answers true
// for most far outside points (it is not vacuous) and false for primitives and watertight meshes.
TEST(DistanceProvenAtLeast, NeverClaimsMoreThanTheBruteForceDistance) {
  const auto holed = ObjectModel::from_mesh(holed_sphere(0.035, 0.02), "holed sphere");
  ASSERT_NE(holed->mesh_field()->sign_grid(), nullptr);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int proven = 0;
  int far_outside = 0;
  for (int i = 0; i < 1500; ++i) {
    const Vector3d q = test::random_point(rng, Vector3d::Constant(0.045));
    const double bound = 0.02 * unit(rng);
    const double brute = test::brute_force_distance(holed->mesh(), q);
    const bool claim = distance_proven_at_least(*holed, q, bound);
    if (claim) {
      ++proven;
      EXPECT_GE(brute, bound) << q.transpose();
      EXPECT_GE(holed->signed_distance(q), bound * (1.0 - 1e-12)) << q.transpose();
    }
    if (brute > bound + 0.004 && holed->signed_distance(q) > 0.0) {
      ++far_outside;
      // Outside the grid's box nothing is decided; inside it a surface-free cell is.
      if (holed->mesh_field()->sign_grid()->sign(q) == 1) {
        EXPECT_TRUE(claim) << q.transpose();
      }
    }
  }
  EXPECT_GT(proven, 100);
  EXPECT_GT(far_outside, 100);
  EXPECT_FALSE(distance_proven_at_least(*holed, Vector3d(0.2, 0, 0), 0.01));  // outside the grid
  EXPECT_FALSE(distance_proven_at_least(*holed, Vector3d::Zero(), 0.01));     // inside
  EXPECT_FALSE(distance_proven_at_least(*holed, Vector3d(0.06, 0, 0), 0.0));  // no positive bound
  const auto primitive = ObjectModel::from_primitive(Primitive::sphere(0.03));
  EXPECT_FALSE(distance_proven_at_least(*primitive, Vector3d(0.1, 0, 0), 0.01));
  const auto watertight = ObjectModel::from_mesh(tessellate(Primitive::sphere(0.03), 0.005), "sphere");
  EXPECT_FALSE(distance_proven_at_least(*watertight, Vector3d(0.05, 0, 0), 0.01));
}

TEST(SignGrid, RawYcbScanAgreesWithItsWindingNumber) {
  const std::filesystem::path path =
      std::filesystem::path(FROGGER_SHARED_DIR) / "ycb" / "016_pear" / "016_pear.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << FROGGER_SKIP_SHARED_ABSENT << " no " << path;
  const auto model = ObjectModel::from_file(path);
  ASSERT_FALSE(model->report().watertight);
  const MeshDistanceField& field = *model->mesh_field();
  ASSERT_NE(field.sign_grid(), nullptr);
  const Agreement a = compare_on_random_points(field, 1000, 11);
  EXPECT_GT(a.decided, 300);
  EXPECT_EQ(a.agree_hierarchical, a.decided);
  EXPECT_EQ(a.agree_exact, a.compared_exact);
}

}  // namespace
}  // namespace frogger
