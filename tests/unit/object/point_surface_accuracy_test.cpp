// Accuracy of point-cloud reconstructions: the reweighted plane fit against the known faces of
// a crease, the noise estimate against the noise put in, the vertex projection against an
// analytic sphere, and the whole reconstruction of a noisy box against its analytic SDF
// (no outward bias: the winding number's areas were once overstated on noisy clouds).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "object/marching_tetrahedra.hpp"
#include "object/object_model.hpp"
#include "object/point_denoise.hpp"
#include "object/point_kd_tree.hpp"
#include "object/point_neighbours.hpp"
#include "object/surface_projection.hpp"

namespace frogger {
namespace {

using Eigen::Vector3d;

// A right-angle crease along the y axis: face A is z = 0 for x <= 0, face B is x = 0 for z <= 0,
// sampled on a 0.5 mm lattice. Points of A within 1.5 mm of the crease: the plain plane of 24
// neighbours tilts toward B and moves them off A; the reweighted one keeps them on A.
TEST(PointDenoise, ReweightedPlaneKeepsCreasePointsOnTheirFace) {
  std::vector<Vector3d> points;
  const double h = 5e-4;
  for (int i = -20; i <= 0; ++i) {
    for (int j = -20; j <= 20; ++j) points.emplace_back(i * h, j * h, 0.0);
  }
  for (int k = -20; k <= -1; ++k) {
    for (int j = -20; j <= 20; ++j) points.emplace_back(0.0, j * h, k * h);
  }
  const PointKdTree tree(points);
  const NeighbourLists neighbours = find_neighbours(tree, points, 24);
  const std::vector<Vector3d> plain = project_to_local_planes(points, neighbours, 0.0);
  const std::vector<Vector3d> reweighted = project_to_local_planes(points, neighbours, 1e-4);
  double worst_plain = 0.0, worst_reweighted = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vector3d& p = points[i];
    if (p.z() != 0.0 || p.x() > -0.5 * h || p.x() < -1.5e-3 || std::abs(p.y()) > 5e-3) continue;
    worst_plain = std::max(worst_plain, std::abs(plain[i].z()));
    worst_reweighted = std::max(worst_reweighted, std::abs(reweighted[i].z()));
  }
  EXPECT_GT(worst_plain, 5e-5);  // the plain fit does pull them (else this tests nothing)
  EXPECT_LT(worst_reweighted, 1e-5);
  // Away from the crease both leave a plane's points on it.
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].z() == 0.0 && points[i].x() < -5e-3 && std::abs(points[i].y()) < 5e-3) {
      EXPECT_NEAR(reweighted[i].z(), 0.0, 1e-12);
      EXPECT_NEAR(plain[i].z(), 0.0, 1e-12);
    }
  }
}

// Gaussian noise of sigma across a plane: the RMS residual of 17 points about their fitted
// plane is sigma * sqrt(14 / 17) in expectation (3 of 17 degrees of freedom go to the plane).
TEST(PointDenoise, NoiseEstimateMatchesTheNoisePutIn) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(-0.05, 0.05);
  const double sigma = 4e-4;
  std::vector<Vector3d> points;
  for (int i = 0; i < 20000; ++i) points.emplace_back(unit(rng), unit(rng), sigma * gauss(rng));
  const PointKdTree tree(points);
  const NeighbourLists neighbours = find_neighbours(tree, points, 16);
  const double estimate = estimate_surface_noise(points, neighbours);
  EXPECT_NEAR(estimate, sigma * std::sqrt(14.0 / 17.0), 0.1 * sigma);
  EXPECT_EQ(estimate_surface_noise({}, NeighbourLists{}), 0.0);
}

// A sphere mesh whose vertices are pushed radially by up to 0.3 mm, and exact samples of the
// upper half of the sphere: vertices near the samples come back to the sphere (within the
// local planes' sagitta r^2 / 2R), vertices with no sample within max_gap stay where they were.
TEST(SurfaceProjection, VerticesReturnToTheSampledSurfaceAndUnseenOnesStay) {
  const double radius = 0.04;
  ScalarGrid grid;
  grid.spacing = 0.002;
  grid.counts = Eigen::Vector3i::Constant(51);
  grid.origin = Vector3d::Constant(-0.05);
  for (int k = 0; k < 51; ++k)
    for (int j = 0; j < 51; ++j)
      for (int i = 0; i < 51; ++i) grid.values.push_back(radius - (grid.origin + grid.spacing * Vector3d(i, j, k)).norm());
  TriangleMesh mesh = marching_tetrahedra(grid);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> push(-3e-4, 3e-4);
  for (Vector3d& v : mesh.vertices) v = (radius + push(rng)) * v.normalized();
  const TriangleMesh before = mesh;
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Vector3d> samples;
  while (samples.size() < 40000) {
    const Vector3d u = Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    if (u.z() > 0.0) samples.push_back(radius * u);
  }
  const PointKdTree tree(samples);
  SurfaceProjectionOptions options;
  options.neighbours = 16;
  options.bandwidth = 1e-4;
  options.max_move = 1e-3;
  options.max_gap = 2e-3;
  const std::size_t moved = project_vertices_onto_samples(mesh, tree, samples, options);
  EXPECT_GT(moved, mesh.vertices.size() / 3);
  int near_checked = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vector3d& v = before.vertices[i];
    if (v.z() > 0.005) {
      EXPECT_NEAR(mesh.vertices[i].norm(), radius, 2e-5) << v.transpose();
      ++near_checked;
    } else if (v.z() < -0.005) {
      EXPECT_EQ(mesh.vertices[i], v);
    }
  }
  EXPECT_GT(near_checked, 100);
}

// 1 mm noise per axis on a box: the reconstruction's signed offset from the true faces (away
// from edges) has a median within 0.1 mm of zero. (Before the areas were measured on the
// denoised samples, this box came out ~0.3 mm too large.)
TEST(PointCloudObject, NoisyBoxReconstructionIsNotBiasedOutward) {
  std::mt19937_64 rng(8);
  const Vector3d half(0.03, 0.025, 0.045);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1e-3);
  auto on_surface = [&]() {
    Vector3d p = half.cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
    const int axis = static_cast<int>(rng() % 3);
    p[axis] = (unit(rng) < 0.0 ? -1.0 : 1.0) * half[axis];
    return p;  // not area-uniform: fine for a bias test
  };
  PointCloud cloud;
  for (int i = 0; i < 30000; ++i) cloud.points.push_back(on_surface() + Vector3d(noise(rng), noise(rng), noise(rng)));
  PointCloudOptions options;
  options.grid_resolution = 64;
  const auto model = ObjectModel::from_point_cloud(cloud, options);
  ASSERT_TRUE(model->point_cloud_report() != nullptr);
  EXPECT_NEAR(model->point_cloud_report()->noise_estimate, 0.7e-3, 0.25e-3);
  std::vector<double> offsets;
  for (int i = 0; i < 3000; ++i) {
    const Vector3d p = on_surface();
    if (((half - p.cwiseAbs()).array() < 0.006).count() > 1) continue;  // near an edge
    offsets.push_back(-model->signed_distance(p));  // > 0: the model lies outside the truth
  }
  ASSERT_GT(offsets.size(), 1000u);
  std::nth_element(offsets.begin(), offsets.begin() + static_cast<std::ptrdiff_t>(offsets.size() / 2), offsets.end());
  EXPECT_NEAR(offsets[offsets.size() / 2], 0.0, 1e-4);
}

}  // namespace
}  // namespace frogger
