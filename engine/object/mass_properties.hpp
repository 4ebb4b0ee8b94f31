#pragma once
// Mass properties of a solid of uniform density bounded by a closed triangle mesh, by the
// divergence theorem over signed tetrahedra (exact for closed, outward-oriented meshes), and
// what to use when the mesh is not closed (an open scan, a triangle soup with inconsistent
// orientation): the divergence-theorem value only where it is trustworthy, else the solid the
// object's signed distance field encloses, integrated on a grid, else the solid oriented
// bounding box — always something a physics engine accepts.

#include <array>
#include <functional>
#include <string>

#include <Eigen/Core>

#include "object/oriented_bounding_box.hpp"
#include "object/triangle_mesh.hpp"

namespace frogger {

struct MassProperties {
  double volume = 0.0;   ///< [m^3]
  double density = 0.0;  ///< [kg/m^3]
  double mass = 0.0;     ///< [kg]
  /// p_OScm: centre of mass in O [m].
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  /// I_Scm_O: rotational inertia about the centre of mass, expressed in O [kg m^2].
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// Mass properties of the solid enclosed by `mesh` at `density`. A mesh with holes gives an
/// approximation (the volume of the cone of faces from a point near the mesh); a negative
/// total volume is treated as inward orientation.
MassProperties compute_mass_properties(const TriangleMesh& mesh, double density);

/// Whether a physics engine can take `m`: finite, volume and mass > 0, and an inertia that is
/// symmetric with principal moments > 0 satisfying the triangle inequality (I_a + I_b ≥ I_c,
/// up to a relative 1e-9), which is what MuJoCo checks ("inertia must have positive
/// eigenvalues", "... must satisfy A + B >= C").
bool is_physically_valid(const MassProperties& m);

/// Whether the divergence-theorem value of a mesh that is not closed can be trusted: it is
/// physically valid and independent of the point the face cones are taken from, as it is for
/// a closed surface. The volume about the vertex centroid and about each corner of the
/// mesh's bounding box must agree within `relative_tolerance` of the volume; a hole changes it
/// by (hole area × distance between the points) / 3, inconsistently oriented faces by far more.
bool open_mesh_mass_properties_trustworthy(const TriangleMesh& mesh, const MassProperties& m,
                                           double relative_tolerance = 0.01);

/// Cells along each axis of a grid of about max(target_cells, 8^3) cells over a box of
/// `extent`: cubic cells, except that an axis shorter than 8 of them gets 8 (so a flat or thin
/// box never asks for more cells than the budget).
std::array<int, 3> grid_cell_counts(const Eigen::Vector3d& extent, int target_cells);

/// Mass properties of the solid {p : inside(p)} within `box`, by the midpoint rule on a grid of
/// about `target_cells` cells (each axis at least 8 cells; a cell inside contributes its
/// volume at its centre plus its own inertia as a small box, so the result is positive
/// definite whenever any cell is inside). Volume 0 when no cell centre is inside.
MassProperties grid_mass_properties(const std::function<bool(const Eigen::Vector3d&)>& inside,
                                    const AxisAlignedBox& box, double density, int target_cells = 32768);

/// The solid box `box` at `density`.
MassProperties box_mass_properties(const OrientedBox& box, double density);

/// The mass properties of an object whose surface is `mesh` and whose inside is `inside` (the
/// sign of its distance field): compute_mass_properties() when `closed` (and physically valid)
/// or when open_mesh_mass_properties_trustworthy(); otherwise grid_mass_properties() over
/// `aabb` when physically valid; otherwise box_mass_properties(obb). When it falls back, a
/// warning naming `source`, what was wrong and what was used is written to `warning` (left
/// empty otherwise).
MassProperties robust_mass_properties(const TriangleMesh& mesh, bool closed, double density,
                                      const std::function<bool(const Eigen::Vector3d&)>& inside,
                                      const AxisAlignedBox& aabb, const OrientedBox& obb, const std::string& source,
                                      std::string& warning);

}  // namespace frogger
