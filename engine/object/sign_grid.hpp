#pragma once
// SignGrid: the inside/outside answer of a mesh with holes (the winding-number sign) computed
// once per object on a regular grid of cells, so that most signed-distance queries of a raw scan
// need no winding-number evaluation.
//
// A cell is *decided* only when both hold:
//  1. no surface in it: the exact unsigned distance from the centre of the block that decided it
//     exceeds the block's half diagonal (so the winding number w is continuous — harmonic — in
//     the cell: it jumps only across the surface);
//  2. the hierarchical winding number at all 8 corners of that block lies on one side of the
//     inside threshold |w| = 1/2 with a margin: all |w| <= 1/2 − margin (outside) or all
//     |w| >= 1/2 + margin (inside).
// Blocks of 2^k cells are tried coarse to fine (one closest-point query per block, the corner
// values memoised), so far-from-surface space costs a few evaluations and only cells near the
// surface are tried one by one. Every other cell, and every point outside the padded box,
// answers 0 (undecided) and the caller computes the winding number there.
//
// Error statement: the grid's sign differs from the sign of WindingNumberField::evaluate only
// where w crosses 1/2 inside a surface-free block whose 8 corners are all at least `margin` away
// from 1/2 — i.e. where w varies by more than the margin between a block's corners and its
// interior. Closed parts of a surface give w ∈ {0, 1} off the surface; the variation comes from
// holes. The oracle test (tests/unit/object/test_sign_grid.cpp) checks agreement on random
// points of holed and non-manifold meshes; the solve-level check is that grasps stay
// bit-identical (README, Profiling).
//
// Memory: one byte per cell, at most max_cells_per_axis^3 (default 64^3 = 256 KiB), reported by
// memory_bytes(); the corner memo (4 bytes per corner) lives only during construction.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "object/triangle_bvh.hpp"
#include "object/winding_number.hpp"

namespace frogger {

struct SignGridSettings {
  /// Cells along the padded box's longest axis; a multiple of block_cells, 8..256.
  int max_cells_per_axis = 64;
  /// Coarsest block edge in cells (a power of two, 1..max_cells_per_axis).
  int block_cells = 8;
  /// The box is the mesh's bounding box grown by this fraction of its longest extent each side.
  double padding_fraction = 0.15;
  /// Corner values must be at least this far from |w| = 1/2, in (0, 0.5).
  double margin = 0.25;
};

class SignGrid {
 public:
  /// Builds the grid over `bvh`'s triangles with `winding` (built over the same bvh). Throws
  /// InputError naming the setting for invalid settings. An empty mesh gives an empty grid
  /// (every answer 0).
  SignGrid(const TriangleBvh& bvh, const WindingNumberField& winding, const SignGridSettings& settings = {});

  /// −1 inside (|w| >= 1/2), +1 outside, 0 undecided (call the winding number). Thread-safe, no
  /// allocation; NaN or infinite points answer 0.
  int sign(const Eigen::Vector3d& p) const;

  /// Cell counts along x, y, z.
  const Eigen::Vector3i& cells() const { return cells_; }
  /// Edge length of a cell [m].
  double cell_size() const { return cell_size_; }
  /// Lower corner of the grid's box [m].
  const Eigen::Vector3d& lower() const { return lower_; }
  /// Fraction of the cells that are decided (inside or outside).
  double decided_fraction() const { return decided_fraction_; }
  /// Closest-point queries and winding-number evaluations spent building the grid.
  std::size_t build_closest_queries() const { return build_closest_queries_; }
  std::size_t build_winding_evaluations() const { return build_winding_evaluations_; }
  /// Wall time the construction took [s] (reported, never used in a decision).
  double build_seconds() const { return build_seconds_; }
  std::size_t memory_bytes() const { return sizeof(*this) + signs_.capacity(); }

 private:
  Eigen::Vector3d lower_ = Eigen::Vector3d::Zero();
  double cell_size_ = 0.0;
  double inverse_cell_size_ = 0.0;
  Eigen::Vector3i cells_ = Eigen::Vector3i::Zero();
  std::vector<std::int8_t> signs_;  // x fastest
  double decided_fraction_ = 0.0;
  std::size_t build_closest_queries_ = 0;
  std::size_t build_winding_evaluations_ = 0;
  double build_seconds_ = 0.0;
};

}  // namespace frogger
