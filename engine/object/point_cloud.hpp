#pragma once
// An observed object: a point cloud in the object frame O (metres), with optional unit outward
// normals and the camera position(s) it was seen from, and the options and report of turning
// it into a closed surface (point_cloud_reconstruction.hpp).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace frogger {

struct PointCloud {
  /// p_OP [m], at least PointCloudOptions::min_points after outlier removal.
  std::vector<Eigen::Vector3d> points;
  /// Empty, or one outward normal per point (any nonzero length; normalised on use).
  std::vector<Eigen::Vector3d> normals;
  /// p_OV [m]: where the camera(s) were. Empty: unknown (normals are then oriented by
  /// propagation over the neighbour graph, seeded at the topmost point facing +z).
  std::vector<Eigen::Vector3d> viewpoints;
  /// Empty, or for each point the viewpoint that saw it. Empty with several viewpoints: each
  /// point is oriented toward its nearest viewpoint.
  std::vector<std::int32_t> view_of_point;
};

struct PointCloudOptions {
  /// Neighbours per point for normals, patch areas and the outlier statistics, in [4, 64].
  int neighbours = 16;
  /// Outliers: points whose mean distance to their neighbours exceeds the cloud's mean by more
  /// than this many standard deviations are dropped; 0 keeps every point. In [0, 100].
  double outlier_std_ratio = 3.0;
  /// Cells of the reconstruction grid along the cloud's longest side, in [16, 256]. The
  /// surface resolves features down to about two cells.
  int grid_resolution = 64;
  /// Move each sample onto the least-squares plane of its neighbours before reconstructing
  /// (point_denoise.hpp): 1 mm sensor noise becomes ~0.2 mm; edges round off by ~a cell.
  bool project_to_local_planes = true;
  std::size_t min_points = 100;
  std::size_t max_points = 4'000'000;
  std::size_t max_viewpoints = 64;
};

/// What reconstruction found, beside the usual MeshReport of the resulting mesh.
struct PointCloudReport {
  std::size_t input_points = 0;
  std::size_t outliers_removed = 0;
  std::size_t points_used = 0;      ///< input points minus outliers
  std::size_t samples = 0;          ///< voxel means the surface was built from
  std::size_t viewpoints = 0;
  bool normals_estimated = false;  ///< false: the given normals were used
  double point_spacing = 0.0;      ///< median distance of a sample to its nearest neighbour [m]
  double grid_cell = 0.0;          ///< cell size of the reconstruction grid [m]
  /// Noise of the samples across the surface before denoising [m]: the median RMS distance of
  /// a sample and its neighbours to their least-squares plane (about 0.7 sigma for Gaussian
  /// noise of sigma per axis on clouds as dense as the grid; curvature adds ~r^2 / 8R).
  double noise_estimate = 0.0;
  /// |signed distance| of the reconstruction at the used points (at most 20,000 of them,
  /// evenly strided) [m]: median and 95th percentile.
  double distance_median = 0.0;
  double distance_p95 = 0.0;
  double reconstruction_seconds = 0.0;
};

}  // namespace frogger
