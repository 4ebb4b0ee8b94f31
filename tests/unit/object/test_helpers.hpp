#pragma once
// Shared helpers of the object tests: random points, brute-force oracles, mesh writers.

#include <Eigen/Core>
#include <random>
#include <string>

#include "object/triangle_mesh.hpp"

namespace frogger::test {

/// Uniform point in the box [-half, half].
Eigen::Vector3d random_point(std::mt19937_64& rng, const Eigen::Vector3d& half);

/// Uniform unit vector.
Eigen::Vector3d random_direction(std::mt19937_64& rng);

/// Closest point of triangle abc to q: barycentric projection, else the best clamped edge
/// projection. Independent of the engine's closest_point_on_triangle.
Eigen::Vector3d oracle_closest_point_on_triangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Signed solid angle of triangle abc seen from q (L'Huilier's theorem), positive when abc is
/// counter-clockwise seen from q. Independent of the engine's triangle_solid_angle.
double oracle_triangle_solid_angle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Unsigned distance to the mesh by checking every triangle (the BVH oracle).
double brute_force_distance(const TriangleMesh& mesh, const Eigen::Vector3d& q);

/// Exact winding number by summing every triangle's solid angle (the sign oracle).
double brute_force_winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& q);

/// Hand-written ASCII STL, binary STL, ASCII PLY and OFF texts of a mesh.
std::string to_ascii_stl(const TriangleMesh& mesh);
std::string to_binary_stl(const TriangleMesh& mesh);
std::string to_ascii_ply(const TriangleMesh& mesh);
std::string to_off(const TriangleMesh& mesh);

}  // namespace frogger::test
