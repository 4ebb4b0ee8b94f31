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
