#include "object/point_cloud_reconstruction.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "common/error.hpp"
#include "object/marching_tetrahedra.hpp"
#include "object/point_denoise.hpp"
#include "object/point_kd_tree.hpp"
#include "object/point_normals.hpp"
#include "object/point_orientation.hpp"
#include "object/point_neighbours.hpp"
#include "object/point_outliers.hpp"
#include "object/point_voxel_downsample.hpp"
#include "object/point_winding_number.hpp"
#include "object/surface_projection.hpp"

namespace frogger {

using Eigen::Vector3d;

namespace {

constexpr double kMaxCoordinate = 1.0e4;  // m, as for meshes
constexpr double kMinExtent = 1.0e-3;     // m
constexpr double kMaxExtent = 10.0;       // m
constexpr int kCoarse = 8;  // fine cells per coarse cell of the evaluation grid (a power of 2)
// Reweighting bandwidths of the denoising and of the final projection, in multiples of the
// estimated noise (of the raw samples, of the denoised ones).
constexpr double kDenoiseBandwidth = 2.0;
constexpr double kProjectionBandwidth = 3.0;
constexpr double kVisibilityBins = 2.0;  // voxels per z-buffer bin of the normals' orientation

std::string millimetres(double metres) {
  std::ostringstream out;
  out.precision(3);
  out << metres * 1e3 << " mm";
  return out.str();
}

std::string vector_text(const Vector3d& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

template <typename T>
std::vector<T> select(const std::vector<T>& values, const std::vector<char>& keep) {
  std::vector<T> out;
  if (values.empty()) return out;
  out.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (keep[i]) out.push_back(values[i]);
  }
  return out;
}

// The winding number minus 1/2 on a grid, evaluated coarse to fine: exactly at every
// kCoarse-th vertex, then level by level (cells of kCoarse, then kCoarse / 2, ... fine cells),
// exactly at the midpoints of a cell that holds points (or lies within one fine cell of one) or
// whose corners disagree in sign, and by trilinear interpolation of its corners elsewhere (all
// of one sign there, so the surface cannot cross such a cell unless a finer neighbour says so).
ScalarGrid evaluate_field(const PointWindingNumber& winding, const std::vector<Vector3d>& points,
                          const Vector3d& lower, double cell, const Eigen::Vector3i& coarse_cells) {
  ScalarGrid grid;
  grid.origin = lower;
  grid.spacing = cell;
  grid.counts = coarse_cells * kCoarse + Eigen::Vector3i::Ones();
  const std::size_t total = grid.index(0, 0, grid.counts.z());
  grid.values.assign(total, 0.0);
  enum : char { kUnknown = 0, kInterpolated = 1, kExact = 2 };
  std::vector<char> state(total, kUnknown);
  auto exact = [&](int i, int j, int k) {
    const std::size_t index = grid.index(i, j, k);
    if (state[index] != kExact) {
      grid.values[index] = winding.evaluate(lower + cell * Vector3d(i, j, k)) - 0.5;
      state[index] = kExact;
    }
  };
  for (int k = 0; k < grid.counts.z(); k += kCoarse) {
    for (int j = 0; j < grid.counts.y(); j += kCoarse) {
      for (int i = 0; i < grid.counts.x(); i += kCoarse) exact(i, j, k);
    }
  }
  for (int size = kCoarse; size >= 2; size /= 2) {
    const Eigen::Vector3i cells = coarse_cells * (kCoarse / size);
    auto cell_index = [&](int i, int j, int k) {
      return static_cast<std::size_t>(i) +
             static_cast<std::size_t>(cells.x()) *
                 (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells.y()) * static_cast<std::size_t>(k));
    };
    // Cells holding a point, and their neighbours across a face the point lies within one fine
    // cell of (the surface may cross into them without a sign change at this level).
    std::vector<char> occupied(cell_index(0, 0, cells.z()), 0);
    for (const Vector3d& p : points) {
      const Vector3d u = (p - lower) / (cell * size);
      const Eigen::Vector3i c = u.array().floor().cast<int>();
      Eigen::Vector3i from = c;
      Eigen::Vector3i to = c;
      for (int axis = 0; axis < 3; ++axis) {
        const double fraction = u[axis] - c[axis];
        if (fraction < 1.0 / size) from[axis] = c[axis] - 1;
        if (fraction > 1.0 - 1.0 / size) to[axis] = c[axis] + 1;
      }
      for (int dk = std::max(from.z(), 0); dk <= std::min(to.z(), cells.z() - 1); ++dk) {
        for (int dj = std::max(from.y(), 0); dj <= std::min(to.y(), cells.y() - 1); ++dj) {
          for (int di = std::max(from.x(), 0); di <= std::min(to.x(), cells.x() - 1); ++di) {
            occupied[cell_index(di, dj, dk)] = 1;
          }
        }
      }
    }
    const int half = size / 2;
    for (int ck = 0; ck < cells.z(); ++ck) {
      for (int cj = 0; cj < cells.y(); ++cj) {
        for (int ci = 0; ci < cells.x(); ++ci) {
          const int i0 = ci * size, j0 = cj * size, k0 = ck * size;
          std::array<double, 8> corner;
          bool positive = false;
          bool negative = false;
          for (int c = 0; c < 8; ++c) {
            corner[c] = grid.values[grid.index(i0 + size * (c & 1), j0 + size * ((c >> 1) & 1), k0 + size * ((c >> 2) & 1))];
            (corner[c] > 0.0 ? positive : negative) = true;
          }
          const bool refine = occupied[cell_index(ci, cj, ck)] || (positive && negative);
          for (int fk = 0; fk <= size; fk += half) {
            for (int fj = 0; fj <= size; fj += half) {
              for (int fi = 0; fi <= size; fi += half) {
                const int i = i0 + fi, j = j0 + fj, k = k0 + fk;
                if (refine) {
                  exact(i, j, k);
                  continue;
                }
                const std::size_t index = grid.index(i, j, k);
                if (state[index] == kExact) continue;
                const double x = static_cast<double>(fi) / size;
                const double y = static_cast<double>(fj) / size;
                const double z = static_cast<double>(fk) / size;
                double interpolated = 0.0;
                for (int c = 0; c < 8; ++c) {
                  interpolated += corner[c] * ((c & 1) ? x : 1 - x) * (((c >> 1) & 1) ? y : 1 - y) *
                                  (((c >> 2) & 1) ? z : 1 - z);
                }
                grid.values[index] = interpolated;  // a refined neighbour may still make it exact
                state[index] = kInterpolated;
              }
            }
          }
        }
      }
    }
  }
  // The grid's boundary lies a margin away from every point: outside, so the surface closes.
  for (int k = 0; k < grid.counts.z(); ++k) {
    for (int j = 0; j < grid.counts.y(); ++j) {
      for (int i = 0; i < grid.counts.x(); ++i) {
        const bool boundary = i == 0 || j == 0 || k == 0 || i + 1 == grid.counts.x() ||
                              j + 1 == grid.counts.y() || k + 1 == grid.counts.z();
        if (boundary) grid.values[grid.index(i, j, k)] = -0.5;
      }
    }
  }
  return grid;
}

}  // namespace

void validate_point_cloud(const PointCloud& cloud, const PointCloudOptions& options, const std::string& name) {
  require(options.neighbours >= 4 && options.neighbours <= 64,
          name + ": neighbours must be in [4, 64], got " + std::to_string(options.neighbours));
  require(std::isfinite(options.outlier_std_ratio) && options.outlier_std_ratio >= 0.0 &&
              options.outlier_std_ratio <= 100.0,
          name + ": outlier_std_ratio must be in [0, 100], got " + std::to_string(options.outlier_std_ratio));
  require(options.grid_resolution >= 16 && options.grid_resolution <= 256,
          name + ": grid_resolution must be in [16, 256], got " + std::to_string(options.grid_resolution));
  require(options.min_points >= 16, name + ": min_points must be at least 16");
  const std::size_t n = cloud.points.size();
  require(n > 0, name + ": points is empty");
  require(n >= options.min_points, name + ": points has " + std::to_string(n) + " points, fewer than the " +
                                       std::to_string(options.min_points) + " a surface needs");
  require(n <= options.max_points, name + ": points has " + std::to_string(n) + " points, more than max_points = " +
                                       std::to_string(options.max_points));
  Vector3d lower = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d upper = -lower;
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3d& p = cloud.points[i];
    // Messages are built only on failure: this loop runs over millions of points.
    if (!p.allFinite()) throw InputError(name + ": points[" + std::to_string(i) + "] is not finite " + vector_text(p));
    if (!(p.cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
      throw InputError(name + ": points[" + std::to_string(i) + "] " + vector_text(p) +
                       " lies more than 10 km from the origin (coordinates are metres)");
    }
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  const double extent = (upper - lower).maxCoeff();
  require(extent >= kMinExtent && extent <= kMaxExtent,
          name + ": points span " + std::to_string(extent) +
              " m, outside [0.001, 10] m (coordinates are metres; is the cloud in mm, or one point repeated?)");
  require(cloud.normals.empty() || cloud.normals.size() == n,
          name + ": normals has " + std::to_string(cloud.normals.size()) + " entries, expected 0 or one per point (" +
              std::to_string(n) + ")");
  for (std::size_t i = 0; i < cloud.normals.size(); ++i) {
    const Vector3d& v = cloud.normals[i];
    const double length = v.norm();  // overflows to inf for components beyond ~1e154
    if (!(v.allFinite() && std::isfinite(length) && length > 1e-12)) {
      throw InputError(name + ": normals[" + std::to_string(i) + "] " + vector_text(v) +
                       " is not a finite nonzero vector");
    }
  }
  require(cloud.viewpoints.size() <= options.max_viewpoints,
          name + ": viewpoints has " + std::to_string(cloud.viewpoints.size()) + " entries, more than " +
              std::to_string(options.max_viewpoints));
  for (std::size_t i = 0; i < cloud.viewpoints.size(); ++i) {
    const Vector3d& v = cloud.viewpoints[i];
    if (!(v.allFinite() && v.cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
      throw InputError(name + ": viewpoints[" + std::to_string(i) + "] " + vector_text(v) +
                       " is not finite or lies more than 10 km from the origin");
    }
  }
  require(cloud.view_of_point.empty() || cloud.view_of_point.size() == n,
          name + ": view_of_point has " + std::to_string(cloud.view_of_point.size()) +
              " entries, expected 0 or one per point (" + std::to_string(n) + ")");
  for (std::size_t i = 0; i < cloud.view_of_point.size(); ++i) {
    const std::int32_t v = cloud.view_of_point[i];
    if (!(v >= 0 && static_cast<std::size_t>(v) < cloud.viewpoints.size())) {
      throw InputError(name + ": view_of_point[" + std::to_string(i) + "] = " + std::to_string(v) +
                       " names no viewpoint (" + std::to_string(cloud.viewpoints.size()) + " given)");
    }
  }
}

TriangleMesh reconstruct_point_cloud(const PointCloud& cloud, const PointCloudOptions& options,
                                     const std::string& name, PointCloudReport& report,
                                     std::vector<std::string>& warnings) {
  validate_point_cloud(cloud, options, name);
  const auto start = std::chrono::steady_clock::now();
  const int k = options.neighbours;
  report = PointCloudReport{};
  report.input_points = cloud.points.size();
  report.viewpoints = cloud.viewpoints.size();

  // 1. Voxel averaging at the grid's cell, sized by a robust extent (1st to 99th percentile per
  // axis) so a few stray points far away do not coarsen the grid.
  const std::size_t n = cloud.points.size();
  Vector3d raw_lower = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d raw_upper = -raw_lower;
  for (const Vector3d& p : cloud.points) {
    raw_lower = raw_lower.cwiseMin(p);
    raw_upper = raw_upper.cwiseMax(p);
  }
  double robust_extent = 0.0;
  {
    std::vector<double> coordinate(n);
    for (int axis = 0; axis < 3; ++axis) {
      for (std::size_t i = 0; i < n; ++i) coordinate[i] = cloud.points[i][axis];
      const auto low = static_cast<std::ptrdiff_t>(0.01 * static_cast<double>(n - 1));
      const auto high = static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(n - 1));
      std::nth_element(coordinate.begin(), coordinate.begin() + low, coordinate.end());
      const double lo = coordinate[static_cast<std::size_t>(low)];
      std::nth_element(coordinate.begin(), coordinate.begin() + high, coordinate.end());
      robust_extent = std::max(robust_extent, coordinate[static_cast<std::size_t>(high)] - lo);
    }
  }
  const double raw_extent = (raw_upper - raw_lower).maxCoeff();
  const double voxel = std::max(robust_extent / options.grid_resolution, raw_extent / 1.0e6);
  DownsampledCloud samples = voxel_downsample(cloud, raw_lower, voxel);
  std::vector<Vector3d> points = std::move(samples.cloud.points);
  std::vector<Vector3d> normals = std::move(samples.cloud.normals);
  std::vector<std::int32_t> view_of_point = std::move(samples.cloud.view_of_point);
  std::vector<std::uint32_t> weight = std::move(samples.weight);

  // 2. Outliers, on the samples (an isolated return stays an isolated sample).
  std::optional<PointKdTree> tree(std::in_place, points);
  NeighbourLists neighbours = find_neighbours(*tree, points, k);
  const std::vector<char> keep = statistical_inliers(neighbours, options.outlier_std_ratio);
  if (std::find(keep.begin(), keep.end(), 0) != keep.end()) {
    for (std::size_t i = 0; i < keep.size(); ++i) {
      if (!keep[i]) report.outliers_removed += weight[i];
    }
    points = select(points, keep);
    normals = select(normals, keep);
    view_of_point = select(view_of_point, keep);
    weight = select(weight, keep);
    require(points.size() >= 4 * static_cast<std::size_t>(k),
            name + ": only " + std::to_string(points.size()) + " samples remain after removing " +
                std::to_string(report.outliers_removed) + " outlier points, too few for a surface");
    tree.emplace(points);
    neighbours = neighbours_after_removal(neighbours, keep, *tree, points);
  }
  report.points_used = n - report.outliers_removed;
  report.samples = points.size();
  require(report.points_used >= options.min_points,
          name + ": only " + std::to_string(report.points_used) + " points remain after removing " +
              std::to_string(report.outliers_removed) + " outliers, fewer than " + std::to_string(options.min_points));
  require(points.size() >= 2 * static_cast<std::size_t>(k),
          name + ": the points fall into only " + std::to_string(points.size()) +
              " grid cells (a line or a tiny patch?): too few for a surface");
  if (report.outliers_removed * 10 > n) {
    warnings.push_back(name + ": " + std::to_string(report.outliers_removed) + " of " + std::to_string(n) +
                       " points were removed as outliers");
  }

  // 3. Noise estimate and denoising.
  // Denoising: each sample onto its neighbourhood's plane, the plane refitted with weights that
  // fade over twice the estimated noise (a crease's other face does not pull the sample in).
  // Then the tree and the neighbour lists over the moved samples: neighbours found in 3-D
  // among noisy points lie in a slab, and patch areas taken from them overstate the spacing;
  // overstated areas raise the winding number inside above 1 and move its 1/2 level outward
  // (measured on a box with 30k points: +0.24 mm at 1 mm noise, +1.0 mm at 2 mm, before this).
  report.noise_estimate = estimate_surface_noise(points, neighbours);
  if (options.project_to_local_planes) {
    const double bandwidth = std::max(kDenoiseBandwidth * report.noise_estimate, 0.25 * voxel);
    points = project_to_local_planes(points, neighbours, bandwidth);
    tree.emplace(points);
    neighbours = find_neighbours(*tree, points, k);
  }

  // 4. Normals and their signs.
  if (normals.empty()) {
    report.normals_estimated = true;
    normals = estimate_pca_normals(points, neighbours);
    // Signed toward the cameras where they saw the point, propagated elsewhere
    // (point_orientation.hpp); z-buffer bins of two voxels hold a few samples each.
    const OrientationSummary orientation =
        orient_normals(points, neighbours, cloud.viewpoints, view_of_point, kVisibilityBins * voxel,
                       report.noise_estimate, normals);
    if (orientation.virtual_cameras) {
      warnings.push_back(name +
                         ": no normals and no viewpoints: normal signs were taken from 14 virtual cameras "
                         "around the cloud and propagated; an inside-out result shows as large distances in the "
                         "report");
    }
    if (orientation.confident == 0) {
      warnings.push_back(name + ": no sample faced a camera: normal signs were propagated from the topmost point");
    }
  }

  // Patch areas: k neighbours within tangential distance r_k cover about pi r_k^2 of surface.
  // Tangential, on the denoised samples: the 3-D distances of noisy points overstate the
  // spacing, and overstated areas raise the winding number inside above 1, which moves its 1/2
  // level outward (by ~0.3 mm at 1 mm noise before this was measured tangentially).
  std::vector<double> areas(points.size());
  std::vector<double> nearest(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int found = neighbours.count(i);
    double farthest = 0.0;
    for (int m = 0; m < found; ++m) {
      const Vector3d d = points[static_cast<std::size_t>(neighbours.at(i, m))] - points[i];
      const double along = normals[i].dot(d);
      farthest = std::max(farthest, d.squaredNorm() - along * along);
    }
    areas[i] = found > 0 ? std::numbers::pi * farthest / found : 0.0;
    nearest[i] = found > 0 ? std::sqrt(neighbours.squared_distance_at(i, 0)) : 0.0;
  }
  std::nth_element(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2), nearest.end());
  report.point_spacing = nearest[nearest.size() / 2];

  // 5. The winding number on a grid with a margin around the points, and its 1/2 level.
  Vector3d lower = Vector3d::Constant(std::numeric_limits<double>::infinity());
  Vector3d upper = -lower;
  for (const Vector3d& p : points) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  const double extent = (upper - lower).maxCoeff();
  const double cell = extent / options.grid_resolution;
  const double margin = 0.1 * extent + 2.0 * cell;
  const Vector3d grid_lower = lower - Vector3d::Constant(margin);
  const Eigen::Vector3i coarse_cells =
      (((upper - lower).array() + 2.0 * margin) / (cell * kCoarse)).ceil().cast<int>().max(1);
  report.grid_cell = cell;
  const PointWindingNumber winding(*tree, normals, areas);
  const ScalarGrid grid = evaluate_field(winding, points, grid_lower, cell, coarse_cells);
  TriangleMesh mesh = marching_tetrahedra(grid);
  require(!mesh.faces.empty(), name + ": the reconstruction is empty (the normals may point inward)");
  // 6. The level set's vertices onto the local planes of the samples (surface_projection.hpp):
  // the grid's interpolation and the samples' softening leave it a fraction of a cell off.
  {
    SurfaceProjectionOptions projection;
    projection.neighbours = std::min(2 * k, 64);  // 6 coefficients: more samples than denoising uses
    projection.bandwidth = std::max(kProjectionBandwidth * estimate_surface_noise(points, neighbours), 0.25 * cell);
    projection.max_move = cell;
    projection.max_gap = 2.0 * cell;
    project_vertices_onto_samples(mesh, *tree, points, projection);
  }
  report.reconstruction_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (cloud.viewpoints.size() == 1) {
    warnings.push_back(name +
                       ": single view: the side the camera did not see is closed by the reconstruction's "
                       "smoothest surface, not observed; grasps touching it are a guess");
  }
  if (report.points_used < 1000 || report.point_spacing > extent / 30.0) {
    warnings.push_back(name + ": sparse cloud: " + std::to_string(report.points_used) + " points, median spacing " +
                       millimetres(report.point_spacing) + " on an object " + millimetres(extent) +
                       " long; features smaller than a few spacings are lost");
  }
  return mesh;
}

}  // namespace frogger
