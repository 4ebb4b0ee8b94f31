#include "memory_estimates.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>

#include <cstdio>

#include <Eigen/Core>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include "object/triangle_bvh.hpp"

namespace frogger::server {

namespace {

constexpr std::size_t kVector3 = sizeof(Eigen::Vector3d);
// The winding-number field's cluster: centre, area normal, 3×3 moment, radius.
constexpr std::size_t kDipole = 2 * kVector3 + sizeof(Eigen::Matrix3d) + sizeof(double);

}  // namespace

std::string mebibytes(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

std::string budget_text(std::size_t budget_bytes) {
  return "the server's memory budget (--cache-mb: " + mebibytes(budget_bytes) + ")";
}

std::size_t estimate_object_bvh_bytes(std::size_t vertices, std::size_t triangles) {
  const std::size_t nodes = triangles == 0 ? 0 : 2 * triangles - 1;
  return sizeof(fcl::BVHModel<fcl::OBBRSSd>) + 512 + vertices * sizeof(fcl::Vector3d) +
         triangles * (sizeof(fcl::Triangle) + sizeof(unsigned int)) + nodes * sizeof(fcl::BVNode<fcl::OBBRSSd>);
}

std::size_t estimate_mesh_object_bytes(std::size_t vertices, std::size_t triangles) {
  // Median splits stop at leaves of 2 to 4 triangles: at most one node per triangle.
  const std::size_t nodes = triangles;
  // Cleaning merges duplicate vertices: a soup read with three per triangle (STL) keeps about
  // one per triangle or fewer.
  const std::size_t kept_vertices = std::min(vertices, triangles);
  const std::size_t per_vertex = kVector3 /* position */ + kVector3 /* pseudonormal */;
  const std::size_t per_triangle = sizeof(Eigen::Vector3i) /* face */ + kVector3 /* normal */ +
                                   sizeof(std::array<Eigen::Vector3d, 3>) /* edge normals */ +
                                   sizeof(std::int32_t) /* BVH slot */ +
                                   sizeof(TriangleBvh::Corners) /* BVH corners */;
  const std::size_t per_node = sizeof(TriangleBvh::Node) + kDipole;
  return 4096 + kept_vertices * per_vertex + triangles * per_triangle + nodes * per_node;
}

std::size_t estimate_mesh_build_peak_bytes(std::size_t vertices, std::size_t triangles) {
  const std::size_t soup = vertices * kVector3 + triangles * sizeof(Eigen::Vector3i);
  // (edge key, face·3 + k) per triangle corner, for the edge pseudonormals.
  const std::size_t edge_uses = 3 * triangles * sizeof(std::pair<std::uint64_t, std::uint32_t>);
  return soup + edge_uses + estimate_mesh_object_bytes(vertices, triangles);
}

// Measured by bench_object_memory: a text OBJ takes 14 times its size while assimp parses it
// (its own model, the scene, the soup), a binary STL 4 times.
std::size_t estimate_mesh_parse_bytes(std::size_t upload_bytes) { return 16 * upload_bytes; }

std::size_t scene_memory_bytes(const RefineScene& scene) {
  return sizeof(RefineScene) + scene.collision_scene()->memory_bytes();
}

// Fitted from above to bench_object_memory's heap measurements of the three built-in hands
// on a mesh (0.06 to 0.26 MiB each; this estimate is 16 to 47 % higher): fixed state
// (optimizer, LP, sampler workspace), the m × nq constraint Jacobians that the problem, the
// validator and the solver each hold (m: collision pairs), and per shape and link poses.
std::size_t workspace_memory_bytes(const RefineScene& scene) {
  const CollisionScene& collision = *scene.collision_scene();
  const auto nq = static_cast<std::size_t>(scene.nq());
  const auto pairs = static_cast<std::size_t>(collision.num_constraints());
  return 64 * 1024 + 4 * sizeof(double) * pairs * (nq + 1) + 512 * collision.shapes().size() +
         256 * scene.robot().links().size();
}

// The sampler keeps a few poses, the hand layout and its IK settings: a few KiB.
std::size_t sampler_memory_bytes(const RefineScene& scene) {
  (void)scene;
  return 8 * 1024;
}

}  // namespace frogger::server
