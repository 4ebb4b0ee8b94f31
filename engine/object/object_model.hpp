#pragma once
// The object to grasp: an immutable, preprocessed mesh or analytic primitive with its signed
// distance field, mass properties and bounding boxes. Build it once, share it across threads
// as std::shared_ptr<const ObjectModel>; every query is const, thread-safe and allocation-free.

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "object/mass_properties.hpp"
#include "object/mesh_distance_field.hpp"
#include "object/mesh_loading.hpp"
#include "object/mesh_report.hpp"
#include "object/oriented_bounding_box.hpp"
#include "object/point_cloud.hpp"
#include "object/primitive.hpp"
#include "object/sdf_query.hpp"
#include "object/triangle_mesh.hpp"

namespace frogger {

class ObjectModel {
 public:
  /// Loads a mesh file (any format assimp reads), merges its meshes with their node
  /// transforms, scales it and preprocesses it. Object frame O = the file's coordinates times
  /// options.scale. Throws InputError naming the file and the reason.
  static std::shared_ptr<const ObjectModel> from_file(const std::filesystem::path& path,
                                                      const MeshLoadOptions& options = {});

  /// Same from a file's bytes; `format_hint` is its extension ("obj", "stl", "glb", ...).
  static std::shared_ptr<const ObjectModel> from_bytes(std::string_view bytes,
                                                       std::string_view format_hint,
                                                       const MeshLoadOptions& options = {});

  /// From a triangle soup already in O (options.scale is applied; `name` appears in messages).
  static std::shared_ptr<const ObjectModel> from_mesh(TriangleMesh mesh, std::string name,
                                                      const MeshLoadOptions& options = {});

  /// Analytic primitive (exact SDF, gradient and Hessian) of uniform `density` [kg/m^3].
  static std::shared_ptr<const ObjectModel> from_primitive(const Primitive& primitive,
                                                           double density = 150.0);

  /// A closed surface reconstructed from an observed point cloud in O (see
  /// point_cloud_reconstruction.hpp: the unseen side is closed, and the report says so), of
  /// uniform `density` [kg/m^3]. Throws InputError naming the field and the reason, prefixed
  /// by `name` (empty: "point cloud (N points)").
  static std::shared_ptr<const ObjectModel> from_point_cloud(const PointCloud& cloud,
                                                             const PointCloudOptions& options = {},
                                                             double density = 150.0, std::string name = {});

  /// Signed distance at p_OQ [m], negative inside.
  double signed_distance(const Eigen::Vector3d& p_OQ) const;

  /// Distance, closest point, gradient and Hessian at p_OQ (see SdfResult, HessianMethod).
  void query(const Eigen::Vector3d& p_OQ, const SdfQueryOptions& options, SdfResult& result) const;

  /// Where the object came from (file path, "bytes (stl)", primitive description, ...).
  const std::string& name() const { return name_; }

  /// The analytic primitive, or nullptr for mesh objects.
  const Primitive* primitive() const { return primitive_ ? &*primitive_ : nullptr; }

  /// The cleaned triangle mesh in O (outward-oriented; what an FCL BVH should be built from).
  /// For primitives: a tessellation with ~2 mm edges, for display and collision fallbacks.
  const TriangleMesh& mesh() const { return field_ ? field_->mesh() : primitive_mesh_; }

  /// The mesh distance field (BVH, pseudonormals, winding numbers); nullptr for primitives.
  const MeshDistanceField* mesh_field() const { return field_.get(); }

  /// Average edge length of mesh() [m].
  double mean_edge_length() const { return mean_edge_length_; }

  const MassProperties& mass_properties() const { return mass_; }
  const AxisAlignedBox& bounding_box() const { return aabb_; }
  const OrientedBox& oriented_box() const { return obb_; }

  /// What preprocessing found and did (primitives: watertight, counts of their tessellation).
  const MeshReport& report() const { return report_; }

  /// The reconstruction's report for point-cloud objects, nullptr otherwise.
  const PointCloudReport* point_cloud_report() const {
    return point_cloud_report_ ? &*point_cloud_report_ : nullptr;
  }

  /// Heap and object bytes held by this model (for a server's cache budget).
  std::size_t memory_bytes() const;

 private:
  ObjectModel() = default;
  static std::shared_ptr<ObjectModel> build_from_soup(TriangleMesh mesh, std::string name,
                                                           const MeshLoadOptions& options);

  std::string name_;
  std::optional<Primitive> primitive_;
  TriangleMesh primitive_mesh_;
  std::unique_ptr<const MeshDistanceField> field_;
  double mean_edge_length_ = 0.0;
  MassProperties mass_;
  AxisAlignedBox aabb_;
  OrientedBox obb_;
  MeshReport report_;
  std::optional<PointCloudReport> point_cloud_report_;
};

}  // namespace frogger
