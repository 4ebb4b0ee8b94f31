#pragma once
// A plain indexed triangle mesh: the exchange format between loading, cleaning, tessellation,
// the distance field and (outside this module) the collision code's FCL BVH.

#include <Eigen/Core>
#include <vector>

namespace frogger {

/// Indexed triangle mesh in the object frame O. Vertices are positions p_OV in metres; each face
/// holds three vertex indices, counter-clockwise when seen from outside (outward normal by the
/// right-hand rule) once the mesh has been cleaned by ObjectModel.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
};

}  // namespace frogger
