// Object collision geometry: primitives stay native, supplied convex pieces are used, a
// non-convex mesh without pieces gets its hull and the warning; convex meshes no warning.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "documented_skip.hpp"

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/primitive_mesh.hpp"
#include "sim/object_collision.hpp"

namespace frogger {
namespace {

TEST(ObjectCollision, PrimitiveIsNative) {
  const auto sphere = ObjectModel::from_primitive(Primitive::sphere(0.03));
  const ObjectCollisionGeometry g = object_collision_geometry(*sphere);
  EXPECT_EQ(g.kind, ObjectCollisionKind::kPrimitive);
  EXPECT_TRUE(g.pieces.empty());
  EXPECT_TRUE(g.warnings.empty());
}

TEST(ObjectCollision, NonConvexMeshWithoutPiecesIsWarnedAbout) {
  const auto cup = load_builtin_object("cup");
  const ObjectCollisionGeometry g = object_collision_geometry(*cup);
  EXPECT_EQ(g.kind, ObjectCollisionKind::kConvexHull);
  ASSERT_EQ(g.pieces.size(), 1u);
  EXPECT_GT(g.hull_excess_volume, 0.3);  // an open cup: the hull fills the inside
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_NE(g.warnings[0].find("physics approximate for non-convex shape"), std::string::npos);
}

TEST(ObjectCollision, ConvexMeshHasNoWarning) {
  const auto box = ObjectModel::from_mesh(tessellate(Primitive::box({0.05, 0.04, 0.1}), 0.01), "box mesh");
  const ObjectCollisionGeometry g = object_collision_geometry(*box);
  EXPECT_EQ(g.kind, ObjectCollisionKind::kConvexHull);
  EXPECT_NEAR(g.hull_excess_volume, 0.0, 1e-6);
  EXPECT_TRUE(g.warnings.empty());
}

TEST(ObjectCollision, PiecesFromACollisionsDirectory) {
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "frogger_test_pieces";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root / "collisions");
  std::ofstream(root / "thing.obj") << "v 0 0 0\n";
  EXPECT_TRUE(find_convex_pieces_directory(root / "thing.obj").empty());  // no piece yet
  for (int k = 0; k < 2; ++k) {
    std::ofstream piece(root / "collisions" / ("piece_" + std::to_string(k) + ".obj"));
    piece << "v 0 0 " << k << "\nv 1 0 " << k << "\nv 0 1 " << k << "\nv 0 0 " << k + 1 << "\n"
          << "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  }
  const std::filesystem::path directory = find_convex_pieces_directory(root / "thing.obj");
  ASSERT_EQ(directory, root / "collisions");
  const auto pieces = load_convex_pieces(directory, 0.5);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_DOUBLE_EQ(pieces[1][0].z(), 0.5);  // scaled, sorted by name
  EXPECT_THROW(load_convex_pieces(root / "missing", 1.0), InputError);
  std::filesystem::remove_all(root);
}

TEST(ObjectCollision, SuppliedYcbPiecesWhenPresent) {
  const std::filesystem::path banana = std::filesystem::path(FROGGER_SHARED_DIR) / "ycb/011_banana/011_banana.obj";
  if (!std::filesystem::exists(banana)) GTEST_SKIP() << FROGGER_SKIP_SHARED_ABSENT << " no " << banana;
  const std::filesystem::path directory = find_convex_pieces_directory(banana);
  ASSERT_FALSE(directory.empty());
  const auto pieces = load_convex_pieces(directory, 1.0);
  EXPECT_GE(pieces.size(), 2u);
}

}  // namespace
}  // namespace frogger
