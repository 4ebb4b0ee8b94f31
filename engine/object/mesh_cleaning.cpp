#include "object/mesh_cleaning.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "common/error.hpp"

namespace frogger {
namespace {

using Eigen::Vector3d;

// A triangle whose sine of its largest-angle deficit is below this is numerically a segment.
constexpr double kDegenerateRelativeArea = 1e-12;

struct PositionKey {
  std::uint64_t bits[3];
  bool operator==(const PositionKey& other) const {
    return bits[0] == other.bits[0] && bits[1] == other.bits[1] && bits[2] == other.bits[2];
  }
};

struct PositionHash {
  std::size_t operator()(const PositionKey& key) const {
    std::uint64_t h = 1469598103934665603ULL;
    for (std::uint64_t b : key.bits) {
      h ^= b + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

PositionKey key_of(const Vector3d& p) {
  PositionKey key{};
  for (int i = 0; i < 3; ++i) {
    const double value = p[i] == 0.0 ? 0.0 : p[i];  // -0.0 and +0.0 are the same point
    std::memcpy(&key.bits[i], &value, sizeof(double));
  }
  return key;
}

bool is_degenerate(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const double twice_area = (b - a).cross(c - a).norm();
  const double longest_squared =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return !(twice_area > kDegenerateRelativeArea * longest_squared);
}

std::uint64_t directed_edge(std::uint32_t from, std::uint32_t to) {
  return (static_cast<std::uint64_t>(from) << 32) | to;
}

}  // namespace

double signed_volume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    six_volume += mesh.vertices[f[0]].dot(mesh.vertices[f[1]].cross(mesh.vertices[f[2]]));
  }
  return six_volume / 6.0;
}

void clean_mesh(TriangleMesh& mesh, const std::string& source, MeshReport& report) {
  report.input_vertex_count = mesh.vertices.size();
  report.input_triangle_count = mesh.faces.size();
  const auto vertex_count = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    require(mesh.vertices[i].allFinite(),
            source + ": vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& face = mesh.faces[f];
    require((face.array() >= 0).all() && (face.array() < vertex_count).all(),
            source + ": triangle " + std::to_string(f) + " refers to a vertex index out of range");
  }

  // Join bit-identical positions (formats like STL repeat every corner).
  std::unordered_map<PositionKey, int, PositionHash> index_of_position;
  index_of_position.reserve(mesh.vertices.size());
  std::vector<int> merged_index(mesh.vertices.size());
  std::vector<Vector3d> unique_vertices;
  unique_vertices.reserve(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto [it, inserted] = index_of_position.try_emplace(
        key_of(mesh.vertices[i]), static_cast<int>(unique_vertices.size()));
    if (inserted) unique_vertices.push_back(mesh.vertices[i]);
    merged_index[i] = it->second;
  }

  // Keep triangles with three distinct corners and a non-vanishing area.
  std::vector<Eigen::Vector3i> kept_faces;
  kept_faces.reserve(mesh.faces.size());
  for (const Eigen::Vector3i& face : mesh.faces) {
    const Eigen::Vector3i f(merged_index[face[0]], merged_index[face[1]], merged_index[face[2]]);
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0] ||
        is_degenerate(unique_vertices[f[0]], unique_vertices[f[1]], unique_vertices[f[2]])) {
      ++report.degenerate_triangles_removed;
      continue;
    }
    kept_faces.push_back(f);
  }
  require(!kept_faces.empty(),
          source + ": the mesh has no triangle of positive area (empty or zero-area mesh)");

  // Drop vertices no triangle uses, so every vertex has a pseudonormal.
  std::vector<int> compact_index(unique_vertices.size(), -1);
  mesh.vertices.clear();
  for (Eigen::Vector3i& f : kept_faces) {
    for (int k = 0; k < 3; ++k) {
      int& slot = compact_index[f[k]];
      if (slot < 0) {
        slot = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(unique_vertices[f[k]]);
      }
      f[k] = slot;
    }
  }
  mesh.vertices.shrink_to_fit();
  mesh.faces = std::move(kept_faces);
  report.duplicate_vertices_merged = report.input_vertex_count - unique_vertices.size();

  // Watertight: every directed edge occurs once and so does its reverse.
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.faces.size());
  for (const Eigen::Vector3i& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      edges.push_back(directed_edge(static_cast<std::uint32_t>(f[k]),
                                    static_cast<std::uint32_t>(f[(k + 1) % 3])));
    }
  }
  std::sort(edges.begin(), edges.end());
  std::size_t orientation_conflicts = 0;
  std::size_t unmatched = 0;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i > 1) orientation_conflicts += j - i - 1;
    const auto from = static_cast<std::uint32_t>(edges[i] >> 32);
    const auto to = static_cast<std::uint32_t>(edges[i] & 0xffffffffULL);
    if (!std::binary_search(edges.begin(), edges.end(), directed_edge(to, from))) ++unmatched;
    i = j;
  }
  // Undirected incidence counts for the report.
  std::vector<std::uint64_t> undirected(edges.size());
  std::transform(edges.begin(), edges.end(), undirected.begin(), [](std::uint64_t e) {
    const auto a = static_cast<std::uint32_t>(e >> 32);
    const auto b = static_cast<std::uint32_t>(e & 0xffffffffULL);
    return directed_edge(std::min(a, b), std::max(a, b));
  });
  std::sort(undirected.begin(), undirected.end());
  for (std::size_t i = 0; i < undirected.size();) {
    std::size_t j = i;
    while (j < undirected.size() && undirected[j] == undirected[i]) ++j;
    if (j - i == 1) ++report.boundary_edges;
    if (j - i > 2) ++report.non_manifold_edges;
    i = j;
  }
  report.watertight = orientation_conflicts == 0 && unmatched == 0 && report.non_manifold_edges == 0;
  if (!report.watertight) {
    report.warnings.push_back(
        source + ": mesh is not watertight (" + std::to_string(report.boundary_edges) +
        " boundary edges, " + std::to_string(report.non_manifold_edges) +
        " non-manifold edges, " + std::to_string(orientation_conflicts) +
        " inconsistently oriented edges); the inside is decided by the generalized winding "
        "number and mass properties are approximate");
  }

  // Outward orientation: a closed mesh enclosing negative volume is inside out.
  if (signed_volume(mesh) < 0.0) {
    for (Eigen::Vector3i& f : mesh.faces) std::swap(f[1], f[2]);
    report.orientation_flipped = true;
    report.warnings.push_back(source + ": faces were oriented inward; flipped them");
  }
  if (report.degenerate_triangles_removed > 0) {
    report.warnings.push_back(source + ": removed " +
                              std::to_string(report.degenerate_triangles_removed) +
                              " degenerate triangles");
  }
  report.vertex_count = mesh.vertices.size();
  report.triangle_count = mesh.faces.size();
}

}  // namespace frogger
