#include "robot/convex_hull.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "common/error.hpp"
#include "object/mesh_loading.hpp"

namespace frogger {
namespace {

// Collects qhull's diagnostics in memory so they can go into the exception text.
class CapturedStream {
 public:
  CapturedStream() : file_(open_memstream(&buffer_, &size_)) {}
  ~CapturedStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(buffer_);
  }
  CapturedStream(const CapturedStream&) = delete;
  CapturedStream& operator=(const CapturedStream&) = delete;
  FILE* file() const { return file_; }
  std::string text() {
    if (file_ != nullptr) std::fflush(file_);
    return buffer_ != nullptr ? std::string(buffer_, size_) : std::string();
  }

 private:
  char* buffer_ = nullptr;
  size_t size_ = 0;
  FILE* file_ = nullptr;
};

}  // namespace

ConvexHull convex_hull_of_points(const std::vector<Eigen::Vector3d>& points, const std::string& what) {
  require(points.size() >= 4, what + ": a convex hull needs at least 4 points, got " +
                                  std::to_string(points.size()));
  std::vector<double> coordinates;
  coordinates.reserve(points.size() * 3);
  for (const Eigen::Vector3d& p : points) {
    require(p.allFinite(), what + ": mesh has non-finite vertex coordinates");
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  }

  CapturedStream errors;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors.file());
  char options[] = "qhull Qt";  // Qt: triangulated output
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(),
                                     False, options, nullptr, errors.file());
  ConvexHull hull;
  if (exit_code == 0) {
    std::map<int, int> hull_index;  // qhull point id -> index in hull.vertices
    facetT* facet = nullptr;
    FORALLfacets {
      int corner[3];
      int n = 0;
      vertexT* vertex = nullptr;
      vertexT** vertexp = nullptr;
      FOREACHvertex_(facet->vertices) {
        if (n < 3) {
          const int id = qh_pointid(qh, vertex->point);
          const auto [it, inserted] = hull_index.emplace(id, static_cast<int>(hull.vertices.size()));
          if (inserted) hull.vertices.push_back(points[static_cast<size_t>(id)]);
          corner[n] = it->second;
        }
        ++n;
      }
      if (n != 3) continue;  // cannot happen with Qt
      Eigen::Vector3i triangle(corner[0], corner[1], corner[2]);
      // qhull's vertex order carries no orientation; fix it against the facet's outward normal.
      const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(triangle[0])];
      const Eigen::Vector3d& b = hull.vertices[static_cast<size_t>(triangle[1])];
      const Eigen::Vector3d& c = hull.vertices[static_cast<size_t>(triangle[2])];
      const Eigen::Vector3d outward(facet->normal[0], facet->normal[1], facet->normal[2]);
      if ((b - a).cross(c - a).dot(outward) < 0.0) std::swap(triangle[1], triangle[2]);
      hull.triangles.push_back(triangle);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0;
  int total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  if (exit_code != 0 || hull.triangles.size() < 4) {
    std::string detail = errors.text();
    if (const size_t end = detail.find('\n', 0); end != std::string::npos) detail.resize(end);
    throw InputError(what + ": convex hull failed (points flat or degenerate?)" +
                     (detail.empty() ? std::string() : ": " + detail));
  }
  return hull;
}

ConvexHull convex_hull_of_mesh(const std::string& mesh_bytes, const std::string& filename,
                               const Eigen::Vector3d& scale) {
  const std::string what = "mesh '" + filename + "'";
  require(!mesh_bytes.empty(), what + ": file is empty");
  require(scale.allFinite() && (scale.array() > 0.0).all() && scale.maxCoeff() <= 1e6,
          what + ": scale must be finite, > 0 and at most 1e6 per axis");
  // The process's one hardened loader (format allowlist, no external files, caps, index and
  // NaN checks); the per-axis URDF scale is applied after it.
  MeshLoadOptions options;
  options.max_triangles = kMaxLinkMeshTriangles;
  options.max_vertices = 3 * kMaxLinkMeshTriangles;
  const std::string format = normalize_format_hint(std::filesystem::path(filename).extension().string());
  const TriangleMesh mesh = read_mesh_bytes(mesh_bytes, format, options, what);
  std::vector<Eigen::Vector3d> points;
  points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& p : mesh.vertices) points.push_back(scale.cwiseProduct(p));
  require(!points.empty(), what + ": has no vertices");
  return convex_hull_of_points(points, what);
}

}  // namespace frogger
