#pragma once
// What preprocessing found and changed in a mesh: returned with every ObjectModel so a server
// can pass it back to the client that registered the object.

#include <cstddef>
#include <string>
#include <vector>

namespace frogger {

struct MeshReport {
  /// Closed, edge-manifold and consistently oriented (every directed edge once, its reverse
  /// once). The sign then comes from pseudonormals; otherwise from the winding number.
  bool watertight = false;
  std::size_t input_vertex_count = 0;
  std::size_t input_triangle_count = 0;
  std::size_t duplicate_vertices_merged = 0;     ///< bit-identical positions joined
  std::size_t degenerate_triangles_removed = 0;  ///< repeated indices or (near) zero area
  std::size_t boundary_edges = 0;                ///< edges with a single adjacent triangle
  std::size_t non_manifold_edges = 0;            ///< edges with three or more triangles
  bool orientation_flipped = false;  ///< faces pointed inward (negative volume) and were flipped
  std::size_t vertex_count = 0;      ///< after cleaning
  std::size_t triangle_count = 0;    ///< after cleaning
  std::vector<std::string> warnings;
};

}  // namespace frogger
