#include "object/mass_properties.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace frogger {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

Vector3d vertex_centroid(const TriangleMesh& mesh) {
  Vector3d centroid = Vector3d::Zero();
  for (const Vector3d& v : mesh.vertices) centroid += v;
  if (!mesh.vertices.empty()) centroid /= static_cast<double>(mesh.vertices.size());
  return centroid;
}

// Signed volume of the cones of the faces from `reference` (reference-independent when the
// surface is closed).
double signed_volume_about(const TriangleMesh& mesh, const Vector3d& reference) {
  double six_volume = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Vector3d a = mesh.vertices[f[0]] - reference;
    const Vector3d b = mesh.vertices[f[1]] - reference;
    const Vector3d c = mesh.vertices[f[2]] - reference;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

}  // namespace

MassProperties compute_mass_properties(const TriangleMesh& mesh, double density) {
  // Second moment of the unit tetrahedron (origin, e_x, e_y, e_z), scaled per face: for the
  // tetrahedron (0, a, b, c) with A = [a b c], int x x^T dV = det(A) A C A^T.
  Matrix3d canonical;
  canonical << 2, 1, 1, 1, 2, 1, 1, 1, 2;
  canonical /= 120.0;
  // Faces are taken about a point near the mesh, which keeps the sums well conditioned.
  const Vector3d reference = vertex_centroid(mesh);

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

bool is_physically_valid(const MassProperties& m) {
  if (!(std::isfinite(m.volume) && m.volume > 0.0 && std::isfinite(m.mass) && m.mass > 0.0)) return false;
  if (!m.center_of_mass.allFinite() || !m.inertia.allFinite()) return false;
  const double scale = m.inertia.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return false;
  if ((m.inertia - m.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(0.5 * (m.inertia + m.inertia.transpose()),
                                                      Eigen::EigenvaluesOnly);
  const Vector3d moments = eigen.eigenvalues();  // ascending
  if (!(moments[0] > 1e-12 * scale)) return false;
  return moments[0] + moments[1] >= moments[2] * (1.0 - 1e-9);
}

bool open_mesh_mass_properties_trustworthy(const TriangleMesh& mesh, const MassProperties& m,
                                           double relative_tolerance) {
  if (!is_physically_valid(m) || mesh.vertices.empty()) return false;
  Vector3d lower = mesh.vertices.front(), upper = mesh.vertices.front();
  for (const Vector3d& v : mesh.vertices) {
    lower = lower.cwiseMin(v);
    upper = upper.cwiseMax(v);
  }
  const double v0 = std::abs(signed_volume_about(mesh, vertex_centroid(mesh)));
  for (int corner = 0; corner < 8; ++corner) {
    const Vector3d p((corner & 1) ? upper.x() : lower.x(), (corner & 2) ? upper.y() : lower.y(),
                     (corner & 4) ? upper.z() : lower.z());
    if (!(std::abs(std::abs(signed_volume_about(mesh, p)) - v0) <= relative_tolerance * v0)) return false;
  }
  return true;
}

std::array<int, 3> grid_cell_counts(const Vector3d& extent, int target_cells) {
  // Cubic cells of edge h with prod(extent / h) = target_cells, except that an axis shorter
  // than 8 cells gets exactly 8 and the others share what is left of the budget. The total
  // stays within a few percent of max(target_cells, 512) however flat or thin the box is (a
  // fuzzed near-planar mesh must not ask for millions of cells).
  constexpr int kMinimumCells = 8;
  std::array<bool, 3> fixed{false, false, false};
  double h = 0.0;
  for (int round = 0; round < 3; ++round) {
    double free_product = 1.0, budget = std::max(1.0, static_cast<double>(target_cells));
    int free_axes = 0;
    for (std::size_t a = 0; a < 3; ++a) {
      if (fixed[a]) {
        budget /= kMinimumCells;
      } else {
        free_product *= extent[static_cast<Eigen::Index>(a)];
        ++free_axes;
      }
    }
    if (free_axes == 0) break;
    h = std::pow(free_product / std::max(budget, 1.0), 1.0 / free_axes);
    bool changed = false;
    for (std::size_t a = 0; a < 3; ++a) {
      if (!fixed[a] && extent[static_cast<Eigen::Index>(a)] / h < kMinimumCells) {
        fixed[a] = true;
        changed = true;
      }
    }
    if (!changed) break;
  }
  std::array<int, 3> n{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double along = fixed[a] || !(h > 0.0) ? kMinimumCells : std::ceil(extent[static_cast<Eigen::Index>(a)] / h);
    n[a] = std::max(kMinimumCells, static_cast<int>(std::min(along, 1.0e6)));
  }
  return n;
}

MassProperties grid_mass_properties(const std::function<bool(const Vector3d&)>& inside, const AxisAlignedBox& box,
                                    double density, int target_cells) {
  MassProperties result;
  result.density = density;
  const Vector3d extent = (box.upper - box.lower).cwiseMax(0.0);
  if (!(extent.minCoeff() > 0.0) || !extent.allFinite() || target_cells < 1) return result;
  const std::array<int, 3> n = grid_cell_counts(extent, target_cells);
  const Vector3d cell(extent.x() / n[0], extent.y() / n[1], extent.z() / n[2]);
  const double cell_volume = cell.prod();

  double count = 0.0;
  Vector3d first = Vector3d::Zero();
  Matrix3d second = Matrix3d::Zero();  // Σ (p − centre)(p − centre)ᵀ over inside cells
  const Vector3d centre = 0.5 * (box.lower + box.upper);
  for (int i = 0; i < n[0]; ++i) {
    for (int j = 0; j < n[1]; ++j) {
      for (int k = 0; k < n[2]; ++k) {
        const Vector3d p = box.lower + cell.cwiseProduct(Vector3d(i + 0.5, j + 0.5, k + 0.5));
        if (!inside(p)) continue;
        const Vector3d d = p - centre;
        count += 1.0;
        first += d;
        second += d * d.transpose();
      }
    }
  }
  if (count == 0.0) return result;
  result.volume = count * cell_volume;
  result.mass = density * result.volume;
  const Vector3d mean = first / count;
  result.center_of_mass = centre + mean;
  // Point masses at the cell centres plus each cell's own second moment (diag(h²)/12).
  Matrix3d covariance = second / count - mean * mean.transpose();
  covariance += (cell.cwiseProduct(cell) / 12.0).asDiagonal();
  covariance *= result.mass;
  result.inertia = covariance.trace() * Matrix3d::Identity() - covariance;
  return result;
}

MassProperties box_mass_properties(const OrientedBox& box, double density) {
  MassProperties result;
  const Vector3d size = 2.0 * box.half_extents.cwiseMax(0.0);
  result.volume = size.prod();
  result.density = density;
  result.mass = density * result.volume;
  result.center_of_mass = box.center;
  const Vector3d s2 = size.cwiseProduct(size);
  const Vector3d principal = result.mass / 12.0 * Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
  result.inertia = box.axes * principal.asDiagonal() * box.axes.transpose();
  return result;
}

MassProperties robust_mass_properties(const TriangleMesh& mesh, bool closed, double density,
                                      const std::function<bool(const Vector3d&)>& inside, const AxisAlignedBox& aabb,
                                      const OrientedBox& obb, const std::string& source, std::string& warning) {
  warning.clear();
  const MassProperties direct = compute_mass_properties(mesh, density);
  if (closed ? is_physically_valid(direct) : open_mesh_mass_properties_trustworthy(mesh, direct)) return direct;
  std::ostringstream message;
  message << source << ": the mass properties of the "
          << (closed ? "closed mesh are not physical" : "surface (not closed) are not trustworthy")
          << " (volume " << direct.volume << " m^3 by the divergence theorem";
  if (!closed) message << ", depends on the reference point or not physical";
  message << "); ";
  const MassProperties grid = grid_mass_properties(inside, aabb, density);
  if (is_physically_valid(grid)) {
    message << "using those of the solid its distance field encloses, integrated on a grid (volume " << grid.volume
            << " m^3)";
    warning = message.str();
    return grid;
  }
  const MassProperties box = box_mass_properties(obb, density);
  message << "its distance field encloses no solid either; using those of its solid oriented bounding box (volume "
          << box.volume << " m^3)";
  warning = message.str();
  return box;
}

}  // namespace frogger
