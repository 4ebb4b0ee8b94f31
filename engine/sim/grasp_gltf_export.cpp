#include "sim/grasp_gltf_export.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "object/primitive_mesh.hpp"
#include "robot/kinematics.hpp"
#include "robot/kinematics_data.hpp"

namespace frogger {
namespace {

constexpr double kEdge = 0.004;  // tessellation of round link shapes (m)

TriangleMesh shape_mesh(const CollisionShape& shape) {
  switch (shape.type) {
    case ShapeType::kBox: return tessellate(Primitive::box(shape.box_size), 1.0);
    case ShapeType::kSphere: return tessellate(Primitive::sphere(shape.radius), kEdge);
    case ShapeType::kCylinder: return tessellate(Primitive::cylinder(shape.radius, shape.length), kEdge);
    case ShapeType::kCapsule: return tessellate(Primitive::capsule(shape.radius, shape.length), kEdge);
    case ShapeType::kConvexMesh:
      if (shape.hull_vertices && shape.hull_triangles) return {*shape.hull_vertices, *shape.hull_triangles};
      return {};
  }
  return {};
}

aiMesh* make_ai_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WG, unsigned material) {
  auto* ai = new aiMesh();
  ai->mMaterialIndex = material;
  ai->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  ai->mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  ai->mVertices = new aiVector3D[ai->mNumVertices];
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d p = X_WG * mesh.vertices[i];
    ai->mVertices[i] = aiVector3D(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  ai->mNumFaces = static_cast<unsigned>(mesh.faces.size());
  ai->mFaces = new aiFace[ai->mNumFaces];
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    aiFace& face = ai->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned>(mesh.faces[f][k]);
  }
  return ai;
}

aiMaterial* make_material(const char* name, float r, float g, float b) {
  auto* material = new aiMaterial();
  const aiString label(name);
  material->AddProperty(&label, AI_MATKEY_NAME);
  const aiColor4D colour(r, g, b, 1.0f);
  material->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
  material->AddProperty(&colour, 1, AI_MATKEY_BASE_COLOR);
  return material;
}

}  // namespace

void export_grasp_gltf(const RobotModel& robot, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Matrix3d& R_ref,
                       const ObjectModel& object, const Eigen::Isometry3d& X_WO, const Eigen::Matrix3Xd& contact_points_W,
                       const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  require(extension == ".glb" || extension == ".gltf",
          "--glb: '" + path.string() + "' must end in .glb (binary) or .gltf (text)");
  require(q.size() == robot.nq(), "export_grasp_gltf: q has " + std::to_string(q.size()) + " entries, robot has nq = " +
                                      std::to_string(robot.nq()));
  KinematicsData kinematics(robot);
  kinematics.R_ref = R_ref;
  forward_kinematics(robot, kinematics, q);

  std::vector<aiMesh*> meshes;
  for (size_t l = 0; l < robot.links().size(); ++l) {
    for (const CollisionShape& shape : robot.links()[l].collision_shapes) {
      const TriangleMesh mesh = shape_mesh(shape);
      if (!mesh.faces.empty()) meshes.push_back(make_ai_mesh(mesh, kinematics.X_WL(static_cast<int>(l)) * shape.X_LG, 0));
    }
  }
  meshes.push_back(make_ai_mesh(object.mesh(), X_WO, 1));
  const TriangleMesh dot = tessellate(Primitive::sphere(0.004), 0.002);
  for (Eigen::Index k = 0; k < contact_points_W.cols(); ++k) {
    Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
    X_WC.translation() = contact_points_W.col(k);
    meshes.push_back(make_ai_mesh(dot, X_WC, 2));
  }

  // aiScene's destructor frees everything hung on it.
  auto scene = std::make_unique<aiScene>();
  scene->mNumMaterials = 3;
  scene->mMaterials = new aiMaterial*[3]{make_material("robot", 0.55f, 0.6f, 0.7f),
                                         make_material("object", 0.95f, 0.55f, 0.2f),
                                         make_material("contact", 0.9f, 0.1f, 0.1f)};
  scene->mNumMeshes = static_cast<unsigned>(meshes.size());
  scene->mMeshes = new aiMesh*[meshes.size()];
  for (size_t i = 0; i < meshes.size(); ++i) scene->mMeshes[i] = meshes[i];
  scene->mRootNode = new aiNode("grasp");
  scene->mRootNode->mNumMeshes = scene->mNumMeshes;
  scene->mRootNode->mMeshes = new unsigned[scene->mNumMeshes];
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) scene->mRootNode->mMeshes[i] = i;

  Assimp::Exporter exporter;
  const char* format = extension == ".glb" ? "glb2" : "gltf2";
  require(exporter.Export(scene.get(), format, path.string()) == AI_SUCCESS,
          "--glb: writing '" + path.string() + "' failed: " + exporter.GetErrorString());
}

}  // namespace frogger
