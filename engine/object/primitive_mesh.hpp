#pragma once
// Watertight, outward-oriented triangle meshes of primitives and of the shapes of our test
// objects: surfaces of revolution (lathe) and unions of grid cells (voxel solids).

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "object/primitive.hpp"
#include "object/triangle_mesh.hpp"

namespace frogger {

/// Mesh of `primitive` whose edges are at most about `max_edge_length` [m] (at least 24
/// segments around round shapes). Vertices lie exactly on the primitive's surface, so the mesh
/// is inscribed in curved shapes and exact for boxes.
TriangleMesh tessellate(const Primitive& primitive, double max_edge_length);

/// Surface of revolution about z of a closed profile: points (radius, z) from a pole on the axis
/// (radius 0) around to another pole. Profile segments are subdivided to `max_edge_length`.
TriangleMesh make_lathe_mesh(const std::vector<Eigen::Vector2d>& profile, double max_edge_length);

/// Boundary of the union of the filled cells of a regular grid: cell (i, j, k) spans
/// lower + cell_size * [i, i+1] x [j, j+1] x [k, k+1] and is solid where filled(i, j, k).
/// The solid must not have cells touching only along an edge or a corner (non-manifold).
TriangleMesh make_voxel_mesh(const Eigen::Vector3d& lower, const Eigen::Vector3d& cell_size,
                             const Eigen::Vector3i& cell_counts,
                             const std::function<bool(int, int, int)>& filled);

/// Right circular cone, base of `radius` at z = -height/2, apex at z = +height/2.
TriangleMesh make_cone_mesh(double radius, double height, double max_edge_length);

/// Open-topped cup: outer radius and height, a side wall and a bottom of the given thicknesses;
/// base at z = 0, rim at z = height.
TriangleMesh make_cup_mesh(double outer_radius, double height, double wall_thickness,
                           double bottom_thickness, double max_edge_length);

/// L-shaped bracket in the x-z plane extruded along y: a horizontal leg of `leg_x` along x and a
/// vertical leg of `leg_z` along z, both `thickness` thick, `width` deep; centred at the origin
/// of its bounding box. Dimensions are rounded to multiples of `cell` (the mesh resolution).
TriangleMesh make_l_bracket_mesh(double leg_x, double leg_z, double thickness, double width,
                                 double cell);

/// A convex piece of a solid: the vertices whose convex hull it is.
using ConvexPiece = std::vector<Eigen::Vector3d>;

/// The exact convex decomposition of make_cup_mesh() with the same arguments: the bottom disk
/// (a prism over the mesh's polygon) and one quadrilateral prism per wall facet. The pieces
/// meet face to face and their union is the mesh's solid (a physics engine needs these: it
/// collides meshes as their hulls, and the cup's hull would fill the cavity).
std::vector<ConvexPiece> make_cup_convex_pieces(double outer_radius, double height, double wall_thickness,
                                                double bottom_thickness, double max_edge_length);

/// The exact convex decomposition of make_l_bracket_mesh() with the same arguments: the
/// horizontal leg and the part of the vertical leg above it, two boxes.
std::vector<ConvexPiece> make_l_bracket_convex_pieces(double leg_x, double leg_z, double thickness, double width,
                                                      double cell);

}  // namespace frogger
