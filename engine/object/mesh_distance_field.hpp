#pragma once
// Signed distance field of a triangle mesh: exact distance via our BVH, sign from
// angle-weighted pseudonormals (watertight meshes) or the generalized winding number (meshes
// with holes), gradient, and the two Hessian estimates of method.md §5.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "object/sdf_query.hpp"
#include "object/sign_grid.hpp"
#include "object/triangle_bvh.hpp"
#include "object/triangle_mesh.hpp"
#include "object/winding_number.hpp"

namespace frogger {

class MeshDistanceField {
 public:
  /// Builds the field over a cleaned, outward-oriented mesh (see clean_mesh). With `watertight`
  /// false the sign comes from the winding number (|w| >= 1/2 is inside), looked up in a
  /// Whether a mesh with holes gets a SignGrid: on meshes of at least 1000 triangles (below,
  /// the winding number is cheaper than building the grid), always, or never (always evaluated).
  enum class SignGridUse { kLargeMeshes, kAlways, kNever };
  MeshDistanceField(TriangleMesh mesh, bool watertight, SignGridUse sign_grid = SignGridUse::kLargeMeshes);

  MeshDistanceField(const MeshDistanceField&) = delete;
  MeshDistanceField& operator=(const MeshDistanceField&) = delete;

  /// Signed distance at p_OQ [m], negative inside. Thread-safe, no allocation.
  double signed_distance(const Eigen::Vector3d& p_OQ) const;

  /// Full query (see SdfResult). Throws InputError for HessianMethod::kPaper without an rng.
  void query(const Eigen::Vector3d& p_OQ, const SdfQueryOptions& options, SdfResult& result) const;

  const TriangleMesh& mesh() const { return mesh_; }
  const TriangleBvh& bvh() const { return bvh_; }
  bool watertight() const { return watertight_; }
  /// Average length of the mesh's edges [m] (sets the kPaper step).
  double mean_edge_length() const { return mean_edge_length_; }
  /// Unit outward face normal of each face.
  const std::vector<Eigen::Vector3d>& face_normals() const { return face_normals_; }
  /// Angle-weighted unit pseudonormal of each vertex.
  const std::vector<Eigen::Vector3d>& vertex_normals() const { return vertex_normals_; }
  /// Winding number at p_OQ (hierarchical approximation).
  double winding_number(const Eigen::Vector3d& p_OQ) const { return winding_.evaluate(p_OQ); }
  const WindingNumberField& winding_field() const { return winding_; }
  /// The precomputed sign of a mesh with holes; nullptr for watertight meshes or when disabled.
  const SignGrid* sign_grid() const { return sign_grid_.get(); }
  std::size_t memory_bytes() const;

 private:
  struct Closest {
    TriangleBvh::Hit hit;
    Eigen::Vector3d feature_normal;
    double sign;
    double distance;  // unsigned
  };
  Closest find_closest(const Eigen::Vector3d& p) const;
  Eigen::Vector3d exact_gradient(const Eigen::Vector3d& p, const Closest& closest) const;
  void smooth_hessian(const Closest& closest, SdfResult& result) const;
  void paper_hessian(const Eigen::Vector3d& p, std::mt19937_64& rng, SdfResult& result) const;

  TriangleMesh mesh_;
  bool watertight_;
  TriangleBvh bvh_;
  WindingNumberField winding_;
  std::unique_ptr<const SignGrid> sign_grid_;
  std::vector<Eigen::Vector3d> face_normals_;
  std::vector<std::array<Eigen::Vector3d, 3>> edge_normals_;  // per face, edge k = (k, k+1)
  std::vector<Eigen::Vector3d> vertex_normals_;
  double mean_edge_length_ = 0.0;
  double surface_band_ = 0.0;  // closer than this, (p - c) has no usable direction
};

}  // namespace frogger
