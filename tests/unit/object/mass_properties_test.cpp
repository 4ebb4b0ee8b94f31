// Mass properties of meshes that are not closed (engine/object/mass_properties): the
// divergence-theorem value where it can be trusted, otherwise the solid the distance field
// encloses on a grid, otherwise the oriented bounding box — always physically valid, with a
// warning. Oracles: the analytic mass properties of boxes and spheres, written out here.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>

#include <Eigen/Geometry>
#include <cmath>

#include "object/mass_properties.hpp"
#include "object/object_model.hpp"

namespace frogger {
namespace {

using ::testing::HasSubstr;

constexpr double kDensity = 500.0;

// The box [-h, h] (+ offset), outward triangles; `flipped` quads (of -x,+x,-y,+y,-z,+z) inward.
TriangleMesh box_mesh(const Eigen::Vector3d& h, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero(),
                      const std::vector<int>& flipped = {}, int omitted = -1) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.push_back(offset + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                                     (i & 4) ? h.z() : -h.z()));
  }
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int q = 0; q < 6; ++q) {
    if (q == omitted) continue;
    const bool flip = std::find(flipped.begin(), flipped.end(), q) != flipped.end();
    const int* c = quads[q];
    for (const Eigen::Vector3i& t : {Eigen::Vector3i(c[0], c[1], c[2]), Eigen::Vector3i(c[0], c[2], c[3])}) {
      mesh.faces.push_back(flip ? Eigen::Vector3i(t[0], t[2], t[1]) : t);
    }
  }
  return mesh;
}

// Every triangle with its own three vertices, moved by a different 1e-9 m each so that no two
// are bit-identical (a soup that vertex merging cannot reconnect).
TriangleMesh as_soup(const TriangleMesh& mesh) {
  TriangleMesh soup;
  int k = 0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    for (int c = 0; c < 3; ++c) {
      soup.vertices.push_back(mesh.vertices[static_cast<size_t>(f[c])] + Eigen::Vector3d::Constant(1e-9 * (++k % 7)));
    }
    const int base = static_cast<int>(soup.vertices.size()) - 3;
    soup.faces.emplace_back(base, base + 1, base + 2);
  }
  return soup;
}

Eigen::Matrix3d analytic_box_inertia(const Eigen::Vector3d& h, double mass) {
  const Eigen::Vector3d s = (2.0 * h).cwiseProduct(2.0 * h);
  return (mass / 12.0 * Eigen::Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y())).asDiagonal();
}

TEST(MassProperties, PhysicalValidityIsWhatMujocoChecks) {
  MassProperties m;
  m.volume = 1e-4;
  m.mass = 0.05;
  m.inertia = Eigen::Vector3d(2e-5, 3e-5, 4e-5).asDiagonal();
  EXPECT_TRUE(is_physically_valid(m));
  MassProperties negative = m;
  negative.inertia(0, 0) = -1e-6;
  EXPECT_FALSE(is_physically_valid(negative));
  MassProperties triangle = m;  // 1 + 2 < 4: no rigid body has these principal moments
  triangle.inertia = Eigen::Vector3d(1e-5, 2e-5, 4e-5).asDiagonal();
  EXPECT_FALSE(is_physically_valid(triangle));
  MassProperties asymmetric = m;
  asymmetric.inertia(0, 1) = 1e-5;
  EXPECT_FALSE(is_physically_valid(asymmetric));
  MassProperties empty = m;
  empty.volume = 0.0;
  EXPECT_FALSE(is_physically_valid(empty));
  MassProperties nan = m;
  nan.center_of_mass.x() = std::nan("");
  EXPECT_FALSE(is_physically_valid(nan));
}

TEST(MassProperties, ClosedSurfacesAreTrustedEvenAsASoup) {
  const Eigen::Vector3d h(0.03, 0.02, 0.05), offset(0.1, -0.05, 0.2);
  const TriangleMesh closed = box_mesh(h, offset);
  EXPECT_TRUE(open_mesh_mass_properties_trustworthy(closed, compute_mass_properties(closed, kDensity)));
  // A soup of the same closed surface: not watertight to the mesh cleaner, but the divergence
  // theorem does not need connectivity, so its value is kept (no warning).
  const auto model = ObjectModel::from_mesh(as_soup(closed), "soup box");
  EXPECT_FALSE(model->report().watertight);
  const MassProperties& m = model->mass_properties();
  EXPECT_NEAR(m.volume, 8.0 * h.prod(), 1e-6 * 8.0 * h.prod());  // the soup's vertices moved by ≤ 6e-9 m
  EXPECT_LT((m.center_of_mass - offset).norm(), 1e-7);
  for (const std::string& w : model->report().warnings) EXPECT_THAT(w, ::testing::Not(HasSubstr("not trustworthy")));
}

bool has_fallback_warning(const ObjectModel& model) {
  for (const std::string& w : model.report().warnings) {
    if (w.find("not trustworthy") != std::string::npos) return true;
  }
  return false;
}

TEST(MassProperties, InconsistentlyOrientedSoupFallsBackToSomethingPhysical) {
  // Three faces inward: the signed cone volumes cancel and the divergence theorem gives ~0;
  // the winding number marks only the region near the corner of the three outward faces.
  const Eigen::Vector3d h(0.03, 0.02, 0.05), offset(0.02, 0.0, -0.01);
  const TriangleMesh mesh = box_mesh(h, offset, {1, 3, 5});
  const MassProperties direct = compute_mass_properties(mesh, kDensity);
  EXPECT_FALSE(open_mesh_mass_properties_trustworthy(mesh, direct));
  const auto model = ObjectModel::from_mesh(mesh, "inconsistent box", {});
  const MassProperties& m = model->mass_properties();
  EXPECT_TRUE(is_physically_valid(m));
  EXPECT_GT(m.volume, 0.0);
  EXPECT_LE(m.volume, 8.0 * h.prod() * (1.0 + 1e-9));
  EXPECT_TRUE(has_fallback_warning(*model));
}

TEST(MassProperties, WithNoSolidInsideTheOrientedBoxIsUsed) {
  const Eigen::Vector3d h(0.03, 0.02, 0.05), offset(0.02, 0.0, -0.01);
  const TriangleMesh mesh = box_mesh(h, offset, {1, 3, 5});
  const auto model = ObjectModel::from_mesh(mesh, "inconsistent box", {});
  std::string warning;
  const MassProperties m = robust_mass_properties(
      mesh, /*closed=*/false, kDensity, [](const Eigen::Vector3d&) { return false; }, model->bounding_box(),
      model->oriented_box(), "inconsistent box", warning);
  EXPECT_TRUE(is_physically_valid(m));
  EXPECT_NEAR(m.volume, 8.0 * h.prod(), 1e-9);  // the OBB of a box is the box
  EXPECT_LT((m.center_of_mass - offset).norm(), 1e-9);
  EXPECT_LT((m.inertia - analytic_box_inertia(h, m.mass)).norm(), 1e-6 * analytic_box_inertia(h, m.mass).norm());
  EXPECT_THAT(warning, HasSubstr("inconsistent box"));
  EXPECT_THAT(warning, HasSubstr("oriented bounding box"));
  // A closed, valid mesh is used as it is, without a warning.
  const MassProperties closed = robust_mass_properties(
      box_mesh(h, offset), /*closed=*/true, kDensity, [](const Eigen::Vector3d&) { return false; },
      model->bounding_box(), model->oriented_box(), "box", warning);
  EXPECT_NEAR(closed.volume, 8.0 * h.prod(), 1e-12);
  EXPECT_TRUE(warning.empty());
}

TEST(MassProperties, OpenBoxUsesTheSolidItsDistanceFieldEncloses) {
  // The +z face missing: the cone volume depends on the reference point; the winding number
  // still marks most of the box inside.
  const Eigen::Vector3d h(0.03, 0.03, 0.04);
  const TriangleMesh mesh = box_mesh(h, Eigen::Vector3d::Zero(), {}, 5);
  EXPECT_FALSE(open_mesh_mass_properties_trustworthy(mesh, compute_mass_properties(mesh, kDensity)));
  const auto model = ObjectModel::from_mesh(mesh, "open box");
  const MassProperties& m = model->mass_properties();
  EXPECT_TRUE(is_physically_valid(m));
  EXPECT_TRUE(has_fallback_warning(*model));
  EXPECT_GT(m.volume, 0.6 * 8.0 * h.prod());
  EXPECT_LE(m.volume, 8.0 * h.prod() * (1.0 + 1e-9));
  EXPECT_LT(std::abs(m.center_of_mass.x()), 1e-3);
  EXPECT_LT(std::abs(m.center_of_mass.y()), 1e-3);
  EXPECT_LT(m.center_of_mass.z(), 1e-9);  // cells near the open face are the ones left out
}

TEST(MassProperties, GridIntegralOfASphereMatchesTheAnalyticValues) {
  const double r = 0.04;
  const Eigen::Vector3d c(0.01, -0.02, 0.03);
  const AxisAlignedBox box{c - Eigen::Vector3d::Constant(r), c + Eigen::Vector3d::Constant(r)};
  const MassProperties m =
      grid_mass_properties([&](const Eigen::Vector3d& p) { return (p - c).norm() < r; }, box, kDensity, 64 * 64 * 64);
  const double volume = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(m.volume, volume, 0.01 * volume);
  EXPECT_LT((m.center_of_mass - c).norm(), 1e-5);
  const double I = 0.4 * kDensity * volume * r * r;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.inertia(a, a), I, 0.02 * I);
  EXPECT_LT(std::abs(m.inertia(0, 1)), 1e-3 * I);
  EXPECT_TRUE(is_physically_valid(m));
  // Nothing inside: no volume.
  EXPECT_EQ(grid_mass_properties([](const Eigen::Vector3d&) { return false; }, box, kDensity).volume, 0.0);
}

// A flat or needle-thin box (a fuzzed near-planar mesh) gets 8 cells along its short axes and
// the rest of the budget along the others: never millions of cells (the 60 ms integral of a
// capsule became minutes under ASan when a 1 µm-thick box asked for 16,000² × 8 cells).
TEST(MassProperties, GridCellCountsStayWithinTheBudgetForFlatAndThinBoxes) {
  const int target = 32768;
  const auto total = [](const std::array<int, 3>& n) { return static_cast<double>(n[0]) * n[1] * n[2]; };
  for (const Eigen::Vector3d& extent :
       {Eigen::Vector3d(0.02, 0.02, 0.02), Eigen::Vector3d(0.02, 0.03, 1e-6), Eigen::Vector3d(1.0, 1e-7, 1e-6),
        Eigen::Vector3d(1e-9, 1e-9, 1e-9), Eigen::Vector3d(5.0, 0.01, 0.2)}) {
    SCOPED_TRACE(extent.transpose());
    const std::array<int, 3> n = grid_cell_counts(extent, target);
    for (int a : n) EXPECT_GE(a, 8);
    EXPECT_LE(total(n), 1.1 * target);
    EXPECT_GE(total(n), 0.9 * target);
  }
  // A cube gets cubic cells: the same count on each axis, 32 for 32³.
  EXPECT_EQ(grid_cell_counts(Eigen::Vector3d::Constant(0.3), target), (std::array<int, 3>{32, 32, 32}));
  // A flat box: 8 across its thickness, equal counts along its two equal long sides.
  const std::array<int, 3> flat = grid_cell_counts(Eigen::Vector3d(0.02, 0.02, 1e-6), target);
  EXPECT_EQ(flat[2], 8);
  EXPECT_EQ(flat[0], flat[1]);
  EXPECT_EQ(flat[0], 64);
}

TEST(MassProperties, SolidOrientedBoxMatchesTheAnalyticValues) {
  OrientedBox box;
  box.center = Eigen::Vector3d(0.1, 0.2, 0.3);
  box.axes = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  box.half_extents = Eigen::Vector3d(0.05, 0.02, 0.01);
  const MassProperties m = box_mass_properties(box, kDensity);
  EXPECT_NEAR(m.volume, 0.1 * 0.04 * 0.02, 1e-15);
  EXPECT_EQ(m.center_of_mass, box.center);
  const Eigen::Matrix3d expected = box.axes * analytic_box_inertia(box.half_extents, m.mass) * box.axes.transpose();
  EXPECT_LT((m.inertia - expected).norm(), 1e-12 * expected.norm());
}

}  // namespace
}  // namespace frogger
