#pragma once
// Iso-surface of a scalar field sampled on a regular grid, by marching tetrahedra over the
// Kuhn (Freudenthal) split of every cell into six tetrahedra around its main diagonal. The
// split is the same in every cell, so neighbouring cells cut shared faces along the same
// diagonals and the surface is closed and edge-manifold wherever the field is negative on the
// grid's boundary (no lookup table: the cases follow from the signs of four values).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "object/triangle_mesh.hpp"

namespace frogger {

/// Values of a field at the vertices of a grid: vertex (i, j, k) sits at
/// origin + spacing * (i, j, k) and its value is values[i + counts.x * (j + counts.y * k)].
struct ScalarGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double spacing = 1.0;
  Eigen::Vector3i counts = Eigen::Vector3i::Zero();  ///< vertices per axis, each >= 2
  std::vector<double> values;

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(counts.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(counts.y()) * static_cast<std::size_t>(k));
  }
};

/// The surface {field = 0} between positive (inside) and negative (outside) values, with
/// outward normals (pointing toward negative values) by the right-hand rule. Vertices are
/// shared between triangles (one per cut grid edge). A value of exactly 0 counts as outside.
TriangleMesh marching_tetrahedra(const ScalarGrid& grid);

}  // namespace frogger
