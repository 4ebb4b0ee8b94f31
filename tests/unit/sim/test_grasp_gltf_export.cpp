// glTF export: a binary .glb that assimp reads back with one mesh per robot shape, the
// object and one per contact point, the object's vertices at X_WO; bad extensions rejected.

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "robot/builtin_robots.hpp"
#include "sim/grasp_gltf_export.hpp"

namespace frogger {
namespace {

TEST(GraspGltfExport, GlbReadsBackWithEveryPart) {
  const RobotModelPtr robot = load_builtin_robot("allegro_rh");
  const auto object = ObjectModel::from_primitive(Primitive::box({0.05, 0.06, 0.07}));
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  Eigen::Matrix3Xd contacts(3, 2);
  contacts << 0.5, 0.5, 0.03, -0.03, 0.0, 0.0;
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "frogger_test_grasp.glb";
  export_grasp_gltf(*robot, robot->nominal_q(), Eigen::Matrix3d::Identity(), *object, X_WO, contacts, path);
  char magic[4] = {};
  std::ifstream(path, std::ios::binary).read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), "glTF");

  int shapes = 0;
  for (const Link& link : robot->links()) shapes += static_cast<int>(link.collision_shapes.size());
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  EXPECT_EQ(static_cast<int>(scene->mNumMeshes), shapes + 1 + 2);
  // Find the object's mesh by its vertex count, check it sits at x = 0.5 ± half the box.
  const aiMesh* box = nullptr;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    if (scene->mMeshes[i]->mNumVertices == object->mesh().vertices.size() && scene->mMeshes[i]->mMaterialIndex == 1) {
      box = scene->mMeshes[i];
    }
  }
  ASSERT_NE(box, nullptr);
  float min_x = 1e9f, max_x = -1e9f;
  for (unsigned v = 0; v < box->mNumVertices; ++v) {
    min_x = std::min(min_x, box->mVertices[v].x);
    max_x = std::max(max_x, box->mVertices[v].x);
  }
  EXPECT_NEAR(min_x, 0.475, 1e-5);
  EXPECT_NEAR(max_x, 0.525, 1e-5);
  std::filesystem::remove(path);
  EXPECT_THROW(export_grasp_gltf(*robot, robot->nominal_q(), Eigen::Matrix3d::Identity(), *object, X_WO, contacts,
                                 std::filesystem::temp_directory_path() / "grasp.obj"),
               InputError);
}

}  // namespace
}  // namespace frogger
