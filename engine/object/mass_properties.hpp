#pragma once
// Mass properties of a solid of uniform density bounded by a closed triangle mesh, by the
// divergence theorem over signed tetrahedra (exact for closed, outward-oriented meshes).

#include <Eigen/Core>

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
/// approximation (the volume of the cone of faces from the origin); a negative total volume is
/// treated as inward orientation.
MassProperties compute_mass_properties(const TriangleMesh& mesh, double density);

}  // namespace frogger
