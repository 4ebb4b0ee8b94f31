// A convex decomposition must fit its mesh (check_convex_pieces_fit_mesh): pieces in the wrong
// units or offset are refused with a message naming the file; the decompositions in
// ../shared/ycb fit their meshes (skipped without ../shared).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "common/error.hpp"
#include "documented_skip.hpp"
#include "object/convex_piece_files.hpp"
#include "object/mesh_loading.hpp"
#include "object/object_model.hpp"

namespace frogger {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Corners of the box [lower, upper].
std::vector<Eigen::Vector3d> corners(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i) {
    points.emplace_back((i & 1) ? upper.x() : lower.x(), (i & 2) ? upper.y() : lower.y(),
                        (i & 4) ? upper.z() : lower.z());
  }
  return points;
}

std::string message_of(const std::vector<std::vector<Eigen::Vector3d>>& pieces) {
  const AxisAlignedBox mesh{Eigen::Vector3d(-0.03, -0.02, -0.05), Eigen::Vector3d(0.03, 0.02, 0.05)};
  const std::vector<fs::path> files = {"dir/collisions/piece_0.obj", "dir/collisions/piece_1.obj"};
  try {
    check_convex_pieces_fit_mesh(mesh, pieces, files, "dir/collisions");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConvexPiecesFit, HalvesOfTheBoxFitWrongUnitsAndOffsetsDoNot) {
  const Eigen::Vector3d lower(-0.03, -0.02, -0.05), upper(0.03, 0.02, 0.05), middle(0.0, 0.02, 0.05);
  const auto left = corners(lower, middle), right = corners(Eigen::Vector3d(0.0, -0.02, -0.05), upper);
  EXPECT_EQ(message_of({left, right}), "");
  // A decomposition bulging 1 mm past the surface still fits.
  auto bulging = right;
  for (Eigen::Vector3d& p : bulging) p *= 1.02;
  EXPECT_EQ(message_of({left, bulging}), "");

  auto millimetres = right;  // mm read as m: 1000× too large
  for (Eigen::Vector3d& p : millimetres) p *= 1000.0;
  const std::string too_large = message_of({left, millimetres});
  EXPECT_THAT(too_large, HasSubstr("piece_1.obj"));
  EXPECT_THAT(too_large, HasSubstr("wrong units"));

  auto shifted = right;  // offset by 10 cm
  for (Eigen::Vector3d& p : shifted) p.x() += 0.1;
  EXPECT_THAT(message_of({left, shifted}), HasSubstr("piece_1.obj"));

  auto tiny_left = left, tiny_right = right;  // 0.001×: inside the box but nowhere near covering it
  for (Eigen::Vector3d& p : tiny_left) p *= 1e-3;
  for (Eigen::Vector3d& p : tiny_right) p *= 1e-3;
  const std::string too_small = message_of({tiny_left, tiny_right});
  EXPECT_THAT(too_small, HasSubstr("dir/collisions"));
  EXPECT_THAT(too_small, HasSubstr("short of the mesh's bounding box"));
}

TEST(ConvexPiecesFit, SharedYcbDecompositionsFitTheirMeshes) {
  const fs::path ycb = fs::path(FROGGER_SHARED_DIR) / "ycb";
  if (!fs::is_directory(ycb)) GTEST_SKIP() << FROGGER_SKIP_SHARED_ABSENT << " no " << ycb;
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(ycb)) {
    const std::string name = entry.path().filename().string();
    for (const std::string& file : {name + "_clean.obj", name + ".obj"}) {
      const fs::path mesh_path = entry.path() / file;
      const fs::path directory = find_convex_pieces_directory(mesh_path);
      if (!fs::exists(mesh_path) || directory.empty()) continue;
      SCOPED_TRACE(mesh_path.string());
      const auto model = ObjectModel::from_file(mesh_path);
      std::vector<std::vector<Eigen::Vector3d>> pieces;
      const std::vector<fs::path> files = convex_piece_files(directory);
      for (const fs::path& piece : files) pieces.push_back(read_mesh_file(piece, {}).vertices);
      EXPECT_NO_THROW(check_convex_pieces_fit_mesh(model->bounding_box(), pieces, files, directory));
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace frogger
