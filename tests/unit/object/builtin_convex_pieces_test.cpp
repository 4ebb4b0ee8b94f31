// The convex decompositions of the non-convex builtin meshes (what the simulator collides):
// every piece is convex by construction, so the check is that their union is the mesh's solid.
// Oracle: qhull's hull of each piece, and the mesh's own signed distance at random points of
// the bounding box (inside the mesh ⇔ inside exactly one piece), plus the volumes.
#include <random>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/mass_properties.hpp"
#include "robot/convex_hull.hpp"

namespace frogger {
namespace {

// Signed distance of p to a convex hull's planes: max over faces (≤ 0 inside).
double hull_plane_distance(const ConvexHull& hull, const Eigen::Vector3d& p) {
  double worst = -1e9;
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d n = (hull.vertices[static_cast<size_t>(t[1])] - a)
                                  .cross(hull.vertices[static_cast<size_t>(t[2])] - a)
                                  .normalized();
    worst = std::max(worst, n.dot(p - a));
  }
  return worst;
}

TEST(BuiltinConvexPieces, UnionIsTheMeshSolid) {
  for (const char* name : {"cup", "l_bracket"}) {
    SCOPED_TRACE(name);
    const auto object = load_builtin_object(name);
    const std::vector<ConvexPiece> pieces = builtin_object_convex_pieces(name);
    ASSERT_GE(pieces.size(), 2u);
    std::vector<ConvexHull> hulls;
    double piece_volume = 0.0;
    for (const ConvexPiece& piece : pieces) {
      hulls.push_back(convex_hull_of_points(piece, name));
      piece_volume += std::abs(compute_mass_properties({hulls.back().vertices, hulls.back().triangles}, 1.0).volume);
    }
    const double mesh_volume = compute_mass_properties(builtin_object_mesh(name), 1.0).volume;
    EXPECT_NEAR(piece_volume, mesh_volume, 1e-9 * mesh_volume + 1e-12);

    const TriangleMesh mesh = builtin_object_mesh(name);
    Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
    for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0;
    for (int k = 0; k < 20000; ++k) {
      const Eigen::Vector3d p = lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
      const double s = object->signed_distance(p);
      if (std::abs(s) < 1e-5) continue;  // too close to the surface to call
      int containing = 0;
      for (const ConvexHull& hull : hulls) containing += hull_plane_distance(hull, p) < 0.0 ? 1 : 0;
      EXPECT_EQ(containing, s < 0.0 ? 1 : 0) << "p = " << p.transpose() << ", s = " << s;
      ++checked;
    }
    EXPECT_GT(checked, 15000);
  }
}

TEST(BuiltinConvexPieces, ConvexAndAnalyticBuiltinsHaveNone) {
  for (const char* name : {"sphere", "box", "cone", "thin_rod", "analytic_box"}) {
    EXPECT_TRUE(builtin_object_convex_pieces(name).empty()) << name;
  }
  EXPECT_THROW(builtin_object_convex_pieces("teapot"), InputError);
}

}  // namespace
}  // namespace frogger
