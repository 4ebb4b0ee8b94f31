#include "object/marching_tetrahedra.hpp"

#include <Eigen/Geometry>
#include <array>
#include <unordered_map>

#include "common/error.hpp"

namespace frogger {

using Eigen::Vector3d;

namespace {

// The six tetrahedra of a cell: corners are bit masks (x = 1, y = 2, z = 4); each walks from
// corner 0 to corner 7 along the axes in one of the six orders.
constexpr std::array<std::array<int, 4>, 6> kTetrahedra = {{
    {0, 1, 3, 7},  // x, y, z
    {0, 1, 5, 7},  // x, z, y
    {0, 2, 3, 7},  // y, x, z
    {0, 2, 6, 7},  // y, z, x
    {0, 4, 5, 7},  // z, x, y
    {0, 4, 6, 7},  // z, y, x
}};

class SurfaceBuilder {
 public:
  explicit SurfaceBuilder(const ScalarGrid& grid) : grid_(grid) {}

  void cell(int i, int j, int k) {
    std::array<std::size_t, 8> ids;
    std::array<double, 8> values;
    std::array<Vector3d, 8> positions;
    bool any_inside = false;
    bool any_outside = false;
    for (int c = 0; c < 8; ++c) {
      const int ci = i + (c & 1);
      const int cj = j + ((c >> 1) & 1);
      const int ck = k + ((c >> 2) & 1);
      ids[c] = grid_.index(ci, cj, ck);
      values[c] = grid_.values[ids[c]];
      positions[c] = grid_.origin + grid_.spacing * Vector3d(ci, cj, ck);
      (values[c] > 0.0 ? any_inside : any_outside) = true;
    }
    if (!any_inside || !any_outside) return;
    for (const auto& tet : kTetrahedra) {
      std::array<int, 4> inside{};
      std::array<int, 4> outside{};
      int n_in = 0;
      int n_out = 0;
      for (const int c : tet) (values[c] > 0.0 ? inside[n_in++] : outside[n_out++]) = c;
      if (n_in == 0 || n_out == 0) continue;
      auto cut = [&](int a, int b) { return edge_vertex(ids[a], ids[b], positions[a], positions[b], values[a], values[b]); };
      // Direction from the inside corners toward the outside ones: the outward side.
      Vector3d centre_in = Vector3d::Zero();
      Vector3d centre_out = Vector3d::Zero();
      for (int m = 0; m < n_in; ++m) centre_in += positions[inside[m]] / n_in;
      for (int m = 0; m < n_out; ++m) centre_out += positions[outside[m]] / n_out;
      const Vector3d outward = centre_out - centre_in;
      if (n_in == 1) {
        emit(cut(inside[0], outside[0]), cut(inside[0], outside[1]), cut(inside[0], outside[2]), outward);
      } else if (n_out == 1) {
        emit(cut(inside[0], outside[0]), cut(inside[1], outside[0]), cut(inside[2], outside[0]), outward);
      } else {
        // Quadrilateral through the cut edges (a,c), (a,d), (b,d), (b,c), in cyclic order.
        const int a = inside[0], b = inside[1], c = outside[0], d = outside[1];
        const int ac = cut(a, c), ad = cut(a, d), bd = cut(b, d), bc = cut(b, c);
        emit(ac, ad, bd, outward);
        emit(ac, bd, bc, outward);
      }
    }
  }

  TriangleMesh take() { return std::move(mesh_); }

 private:
  int edge_vertex(std::size_t id_a, std::size_t id_b, const Vector3d& p_a, const Vector3d& p_b,
                  double f_a, double f_b) {
    const std::uint64_t lo = std::min(id_a, id_b);
    const std::uint64_t hi = std::max(id_a, id_b);
    const std::uint64_t key = (hi << 32) | lo;
    const auto [it, inserted] = edges_.try_emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) {
      // f_a and f_b have opposite signs (one > 0, the other <= 0), so t is in (0, 1].
      const double t = f_a / (f_a - f_b);
      mesh_.vertices.push_back(p_a + t * (p_b - p_a));
    }
    return it->second;
  }

  void emit(int a, int b, int c, const Vector3d& outward) {
    const Vector3d& pa = mesh_.vertices[a];
    const Vector3d normal = (mesh_.vertices[b] - pa).cross(mesh_.vertices[c] - pa);
    if (normal.dot(outward) < 0.0) std::swap(b, c);
    mesh_.faces.emplace_back(a, b, c);
  }

  const ScalarGrid& grid_;
  TriangleMesh mesh_;
  std::unordered_map<std::uint64_t, int> edges_;
};

}  // namespace

TriangleMesh marching_tetrahedra(const ScalarGrid& grid) {
  require((grid.counts.array() >= 2).all(), "marching_tetrahedra: the grid needs >= 2 vertices per axis");
  require(grid.values.size() == grid.index(0, 0, grid.counts.z()),
          "marching_tetrahedra: values must have one entry per grid vertex");
  require(static_cast<double>(grid.values.size()) < 4.0e9, "marching_tetrahedra: grid too large");
  SurfaceBuilder builder(grid);
  for (int k = 0; k + 1 < grid.counts.z(); ++k) {
    for (int j = 0; j + 1 < grid.counts.y(); ++j) {
      for (int i = 0; i + 1 < grid.counts.x(); ++i) builder.cell(i, j, k);
    }
  }
  return builder.take();
}

}  // namespace frogger
