#include "object/mass_properties.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace frogger {

using Eigen::Matrix3d;
using Eigen::Vector3d;

MassProperties compute_mass_properties(const TriangleMesh& mesh, double density) {
  // Second moment of the unit tetrahedron (origin, e_x, e_y, e_z), scaled per face: for the
  // tetrahedron (0, a, b, c) with A = [a b c], int x x^T dV = det(A) A C A^T.
  Matrix3d canonical;
  canonical << 2, 1, 1, 1, 2, 1, 1, 1, 2;
  canonical /= 120.0;
  // Faces are taken about a point near the mesh, which keeps the sums well conditioned.
  Vector3d reference = Vector3d::Zero();
  for (const Vector3d& v : mesh.vertices) reference += v;
  if (!mesh.vertices.empty()) reference /= static_cast<double>(mesh.vertices.size());

  double volume = 0.0;
  Vector3d first_moment = Vector3d::Zero();
  Matrix3d second_moment = Matrix3d::Zero();
  for (const Eigen::Vector3i& f : mesh.faces) {
    Matrix3d corners;
    corners.col(0) = mesh.vertices[f[0]] - reference;
    corners.col(1) = mesh.vertices[f[1]] - reference;
    corners.col(2) = mesh.vertices[f[2]] - reference;
    const double determinant = corners.determinant();
    volume += determinant / 6.0;
    first_moment += determinant / 24.0 * corners.rowwise().sum();
    second_moment += determinant * corners * canonical * corners.transpose();
  }
  if (volume < 0.0) {
    volume = -volume;
    first_moment = -first_moment;
    second_moment = -second_moment;
  }
  MassProperties result;
  result.volume = volume;
  result.density = density;
  result.mass = density * volume;
  if (!(volume > 0.0)) return result;
  const Vector3d com_from_reference = first_moment / volume;
  result.center_of_mass = reference + com_from_reference;
  // Covariance about the centre of mass, then I = tr(C) 1 - C.
  const Matrix3d covariance =
      density * (second_moment - volume * com_from_reference * com_from_reference.transpose());
  result.inertia = covariance.trace() * Matrix3d::Identity() - covariance;
  return result;
}

}  // namespace frogger
