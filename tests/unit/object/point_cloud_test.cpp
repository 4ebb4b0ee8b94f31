// Point-cloud objects: the kd-tree against brute force, neighbour lists after removal against
// a fresh search, the fast winding number against its plain sum and the analytic
// inside/outside, marching tetrahedra against an analytic sphere, normal estimation, the
// z-buffer against the analytic visibility of a sphere, orientation (one viewpoint on a full
// sphere, a part no camera saw), the whole reconstruction against the analytic SDF of sampled
// spheres, boxes and a can with a recessed lid, and bad input.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "common/error.hpp"
#include "object/marching_tetrahedra.hpp"
#include "object/object_model.hpp"
#include "object/point_cloud_reconstruction.hpp"
#include "object/point_kd_tree.hpp"
#include "object/point_neighbours.hpp"
#include "object/point_normals.hpp"
#include "object/point_orientation.hpp"
#include "object/point_outliers.hpp"
#include "object/point_visibility.hpp"
#include "object/point_winding_number.hpp"
#include "object/primitive.hpp"
#include "test_helpers.hpp"

namespace frogger {
namespace {

using Eigen::Vector3d;

// Uniform samples of a sphere of `radius` at `centre` with outward normals.
void sample_sphere(std::mt19937_64& rng, const Vector3d& centre, double radius, std::size_t n,
                   std::vector<Vector3d>& points, std::vector<Vector3d>& normals) {
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3d u = test::random_direction(rng);
    points.push_back(centre + radius * u);
    normals.push_back(u);
  }
}

// Uniform samples of the surface of a box of full `size` centred at the origin (by area).
void sample_box(std::mt19937_64& rng, const Vector3d& size, std::size_t n, std::vector<Vector3d>& points,
                std::vector<Vector3d>& normals) {
  const Vector3d half = 0.5 * size;
  const std::array<double, 3> face_area = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  const double total = 2.0 * (face_area[0] + face_area[1] + face_area[2]);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    double pick = unit(rng) * total;
    int axis = 0;
    while (axis < 2 && pick > 2.0 * face_area[axis]) pick -= 2.0 * face_area[axis++];
    const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
    Vector3d p = test::random_point(rng, half);
    p[axis] = sign * half[axis];
    points.push_back(p);
    normals.push_back(sign * Vector3d::Unit(axis));
  }
}

double box_sdf(const Vector3d& p, const Vector3d& half) {
  const Vector3d q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

TEST(PointKdTree, KNearestMatchesBruteForce) {
  std::mt19937_64 rng(1);
  std::vector<Vector3d> points;
  for (int i = 0; i < 3000; ++i) points.push_back(test::random_point(rng, Vector3d(0.1, 0.05, 0.02)));
  points.push_back(points[7]);  // a duplicate
  const PointKdTree tree(points);
  std::vector<PointKdTree::Neighbour> found(12);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d q = test::random_point(rng, Vector3d(0.12, 0.06, 0.03));
    const auto skip = static_cast<std::int32_t>(trial % 5 == 0 ? trial : -1);
    ASSERT_EQ(tree.k_nearest(q, 12, skip, found), 12);
    std::vector<double> brute;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (static_cast<std::int32_t>(i) != skip) brute.push_back((points[i] - q).squaredNorm());
    }
    std::sort(brute.begin(), brute.end());
    for (int m = 0; m < 12; ++m) {
      EXPECT_DOUBLE_EQ(found[m].squared_distance, brute[m]);
      EXPECT_DOUBLE_EQ((points[found[m].index] - q).squaredNorm(), found[m].squared_distance);
      EXPECT_NE(found[m].index, skip);
    }
  }
  // Fewer points than asked for.
  const PointKdTree small(std::vector<Vector3d>{Vector3d::Zero(), Vector3d::UnitX()});
  EXPECT_EQ(small.k_nearest(Vector3d::Zero(), 5, -1, found), 2);
}

// Removing points: the renumbered lists of untouched points and the re-queried lists of the
// others are the lists a fresh search over the kept points finds.
TEST(PointNeighbours, ListsAfterRemovalMatchAFreshSearch) {
  std::mt19937_64 rng(16);
  std::vector<Vector3d> points;
  for (int i = 0; i < 3000; ++i) points.push_back(test::random_point(rng, Vector3d(0.05, 0.03, 0.02)));
  const PointKdTree tree(points);
  const NeighbourLists before = find_neighbours(tree, points, 12);
  std::vector<char> keep(points.size(), 1);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  for (int i = 0; i < 150; ++i) keep[pick(rng)] = 0;
  std::vector<Vector3d> kept;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) kept.push_back(points[i]);
  }
  const PointKdTree kept_tree(kept);
  const NeighbourLists fresh = find_neighbours(kept_tree, kept, 12);
  const NeighbourLists updated = neighbours_after_removal(before, keep, kept_tree, kept);
  EXPECT_EQ(updated.k, fresh.k);
  EXPECT_EQ(updated.index, fresh.index);
  EXPECT_EQ(updated.squared_distance, fresh.squared_distance);
}

TEST(PointWindingNumber, HierarchyMatchesPlainSumAndSeparatesInsideFromOutside) {
  std::mt19937_64 rng(2);
  std::vector<Vector3d> points, normals;
  const double radius = 0.05;
  sample_sphere(rng, Vector3d::Zero(), radius, 20000, points, normals);
  const PointKdTree tree(points);
  // Equal patch areas summing to the sphere's area.
  const std::vector<double> areas(points.size(), 4.0 * std::numbers::pi * radius * radius / points.size());
  const PointWindingNumber winding(tree, normals, areas);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector3d q = test::random_point(rng, Vector3d::Constant(0.1));
    const double exact = winding.evaluate_exact(q);
    // The far field drops the softening and the second-order terms: up to ~0.02 next to the
    // surface, where w climbs from 0 to 1 within a few point spacings, so the 1/2 level moves by
    // a small fraction of a spacing.
    EXPECT_NEAR(winding.evaluate(q), exact, 0.03) << q.transpose();
    const double r = q.norm();
    // Away from the surface (more than a few point spacings), the winding number is 1 or 0.
    if (r < radius - 0.005) {
      EXPECT_NEAR(exact, 1.0, 0.03);
    }
    if (r > radius + 0.005) {
      EXPECT_NEAR(exact, 0.0, 0.03);
    }
  }
}

TEST(MarchingTetrahedra, SphereLevelSetIsClosedAndOnTheSphere) {
  ScalarGrid grid;
  const double radius = 0.037;
  grid.spacing = 0.004;
  grid.origin = Vector3d::Constant(-0.05);
  grid.counts = Eigen::Vector3i::Constant(26);
  for (int k = 0; k < 26; ++k) {
    for (int j = 0; j < 26; ++j) {
      for (int i = 0; i < 26; ++i) {
        grid.values.push_back(radius - (grid.origin + grid.spacing * Vector3d(i, j, k)).norm());
      }
    }
  }
  const TriangleMesh mesh = marching_tetrahedra(grid);
  ASSERT_GT(mesh.faces.size(), 1000u);
  // Linear interpolation of a smooth field along a cell edge: the vertex lies within
  // O(h^2 / R) of the sphere.
  for (const Vector3d& v : mesh.vertices) EXPECT_NEAR(v.norm(), radius, grid.spacing * grid.spacing / radius);
  const auto model = ObjectModel::from_mesh(mesh, "marching sphere");
  EXPECT_TRUE(model->report().watertight);
  EXPECT_FALSE(model->report().orientation_flipped);
  const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
  EXPECT_NEAR(model->mass_properties().volume, volume, 0.02 * volume);
}

TEST(PointNormals, PcaNormalsOrientedTowardViewpointsAndByPropagation) {
  std::mt19937_64 rng(3);
  std::vector<Vector3d> points, truth;
  sample_sphere(rng, Vector3d(0.2, 0.0, 0.1), 0.04, 5000, points, truth);
  const PointKdTree tree(points);
  const NeighbourLists neighbours = find_neighbours(tree, points, 16);
  const std::vector<Vector3d> raw = estimate_pca_normals(points, neighbours);
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_GT(std::abs(raw[i].dot(truth[i])), 0.97);
  // Propagation: every sign outward.
  std::vector<Vector3d> propagated = raw;
  orient_by_propagation(points, neighbours, propagated);
  std::size_t outward = 0;
  for (std::size_t i = 0; i < points.size(); ++i) outward += propagated[i].dot(truth[i]) > 0.0;
  EXPECT_EQ(outward, points.size());
  // Viewpoints: six cameras around; each point assigned to the camera that sees it.
  std::vector<Vector3d> cameras;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double s : {-1.0, 1.0}) cameras.push_back(Vector3d(0.2, 0.0, 0.1) + s * 0.5 * Vector3d::Unit(axis));
  }
  std::vector<Vector3d> viewed = raw;
  orient_toward_viewpoints(points, cameras, {}, viewed);
  outward = 0;
  for (std::size_t i = 0; i < points.size(); ++i) outward += viewed[i].dot(truth[i]) > 0.0;
  EXPECT_EQ(outward, points.size());
}

// The z-buffer of a sphere seen from outside: a point is visible exactly when the camera lies
// above its tangent plane. Away from the silhouette (15 degrees either side), the visible ones
// sit within a bin-and-slope tolerance of the nearest point of their 3 x 3 bins and the hidden
// ones about the sphere's thickness along the ray behind it.
TEST(PointVisibility, DepthBehindNearestSeparatesTheSeenAndTheHiddenHalfOfASphere) {
  std::mt19937_64 rng(12);
  std::vector<Vector3d> points, normals;
  const Vector3d centre(0.1, -0.05, 0.2);
  const double radius = 0.04;
  sample_sphere(rng, centre, radius, 20000, points, normals);
  const Vector3d camera = centre + Vector3d(0.3, 0.2, 0.4);
  const double bin = 0.003;
  auto cosine_of = [&](std::size_t i) { return normals[i].dot((camera - points[i]).normalized()); };
  const double margin = std::sin(15.0 * std::numbers::pi / 180.0);
  const std::vector<double> behind = depth_behind_nearest(points, {}, camera, bin);
  ASSERT_EQ(behind.size(), points.size());
  int seen = 0, hidden = 0, unplaced_away_from_silhouette = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double cosine = cosine_of(i);
    if (std::abs(cosine) < margin) continue;
    EXPECT_GE(behind[i], 0.0);
    if (!std::isfinite(behind[i])) {
      // Only within two bins of the silhouette, in the image: the point's ray passes within
      // 2 bins * sqrt(2) + a bin of the sphere's rim.
      const Vector3d ray = (points[i] - camera).normalized();
      const Vector3d to_centre = centre - camera;
      const double miss = (to_centre - to_centre.dot(ray) * ray).norm();  // ray to centre
      const double rim = radius - miss;
      unplaced_away_from_silhouette += rim > 4.0 * bin ? 1 : 0;
      continue;
    }
    if (cosine > 0.0) {
      ++seen;
      EXPECT_LT(behind[i], bin * (1.0 + 2.0 * std::sqrt(1.0 - cosine * cosine) / cosine)) << i;
    } else {
      ++hidden;
      EXPECT_GT(behind[i], 2.0 * radius * std::abs(cosine) - 2.0 * bin) << i;
    }
  }
  EXPECT_EQ(unplaced_away_from_silhouette, 0);
  EXPECT_GT(seen, 3000);
  EXPECT_GT(hidden, 3000);
  // A subset is binned on its own: the hidden half alone is the surface nearest the camera.
  std::vector<std::int32_t> far_half;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (cosine_of(i) < -0.5) far_half.push_back(static_cast<std::int32_t>(i));
  }
  const std::vector<double> alone = depth_behind_nearest(points, far_half, camera, bin);
  ASSERT_EQ(alone.size(), far_half.size());
  int small = 0;
  for (const double d : alone) small += d < 2.0 * bin ? 1 : 0;
  EXPECT_GT(small, static_cast<int>(far_half.size() / 2));
}

std::size_t count_outward(const std::vector<Vector3d>& normals, const std::vector<Vector3d>& truth) {
  std::size_t outward = 0;
  for (std::size_t i = 0; i < normals.size(); ++i) outward += normals[i].dot(truth[i]) > 0.0;
  return outward;
}

// A full sphere with one viewpoint: signing every normal toward the camera turns the far half
// inward (the previous rule); orient_normals signs the half the camera sees and propagates
// the rest.
TEST(PointOrientation, FullSphereWithOneViewpointIsOrientedOutward) {
  std::mt19937_64 rng(13);
  std::vector<Vector3d> points, truth;
  sample_sphere(rng, Vector3d(0.0, 0.02, 0.1), 0.04, 8000, points, truth);
  const PointKdTree tree(points);
  const NeighbourLists neighbours = find_neighbours(tree, points, 16);
  const std::vector<Vector3d> raw = estimate_pca_normals(points, neighbours);
  const std::vector<Vector3d> camera = {Vector3d(0.0, 0.02, 0.6)};
  std::vector<Vector3d> toward = raw;
  orient_toward_viewpoints(points, camera, {}, toward);
  EXPECT_LT(count_outward(toward, truth), points.size() * 6 / 10);  // the far half inward
  std::vector<Vector3d> oriented = raw;
  const OrientationSummary summary = orient_normals(points, neighbours, camera, {}, 0.004, 0.0, oriented);
  EXPECT_EQ(count_outward(oriented, truth), points.size());
  EXPECT_GT(summary.confident, points.size() / 6);
  EXPECT_EQ(summary.confident + summary.propagated, points.size());
  EXPECT_EQ(summary.unanchored_parts, 0u);
  EXPECT_FALSE(summary.virtual_cameras);
  // The same cloud as two views, each point with the camera that saw it (front and back).
  const std::vector<Vector3d> two = {Vector3d(0.0, 0.02, 0.6), Vector3d(0.0, 0.02, -0.4)};
  std::vector<std::int32_t> view_of_point;
  for (const Vector3d& n : truth) view_of_point.push_back(n.z() > 0.0 ? 0 : 1);
  oriented = raw;
  orient_normals(points, neighbours, two, view_of_point, 0.004, 0.0, oriented);
  EXPECT_EQ(count_outward(oriented, truth), points.size());
}

// A part no camera saw confidently is signed toward the viewpoints on balance: a cap seen from
// below (as a sparse depth image's half-sphere is) would be turned inward by the normals-up vote.
TEST(PointOrientation, UnanchoredCapIsSignedTowardItsCamera) {
  std::mt19937_64 rng(17);
  std::vector<Vector3d> all, truth_all, points, truth;
  sample_sphere(rng, Vector3d(0.0, 0.0, 0.3), 0.05, 4000, all, truth_all);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (truth_all[i].z() < -0.3) {
      points.push_back(all[i]);
      truth.push_back(truth_all[i]);
    }
  }
  const PointKdTree tree(points);
  const NeighbourLists neighbours = find_neighbours(tree, points, 16);
  const std::vector<Vector3d> raw = estimate_pca_normals(points, neighbours);
  const std::vector<char> none(points.size(), 0);
  std::vector<Vector3d> up = raw;
  EXPECT_EQ(propagate_signs(points, neighbours, none, up), 1u);
  EXPECT_EQ(count_outward(up, truth), 0u);  // the highest points' normals up: all inward
  std::vector<Vector3d> toward = raw;
  EXPECT_EQ(propagate_signs(points, neighbours, none, toward, {Vector3d::Zero()}), 1u);
  EXPECT_EQ(count_outward(toward, truth), points.size());
}

TEST(PointOutliers, StrayPointsAreRemovedSurfacePointsKept) {
  std::mt19937_64 rng(4);
  std::vector<Vector3d> points, normals;
  sample_sphere(rng, Vector3d::Zero(), 0.05, 4000, points, normals);
  for (int i = 0; i < 20; ++i) points.push_back(0.3 * test::random_direction(rng));  // far strays
  const PointKdTree tree(points);
  const std::vector<char> keep = statistical_inliers(find_neighbours(tree, points, 16), 3.0);
  std::size_t kept_surface = 0;
  for (std::size_t i = 0; i < 4000; ++i) kept_surface += keep[i];
  for (std::size_t i = 4000; i < points.size(); ++i) EXPECT_FALSE(keep[i]) << i;
  EXPECT_GT(kept_surface, 3950u);
}

// Tests reconstruct on a coarser grid than the default (48 cells along the longest side, not
// 64) to stay short under sanitizers; bounds are stated for that grid.
PointCloudOptions test_options() {
  PointCloudOptions options;
  options.grid_resolution = 48;
  return options;
}

// The reconstruction of a sampled sphere follows the analytic SDF within half a grid cell.
TEST(PointCloudObject, SphereCloudReconstructsTheSphere) {
  std::mt19937_64 rng(5);
  const double radius = 0.05;
  const Vector3d centre(0.01, -0.02, 0.3);
  PointCloud cloud;
  std::vector<Vector3d> normals;
  sample_sphere(rng, centre, radius, 8000, cloud.points, normals);
  for (const bool with_normals : {false, true}) {
    if (with_normals) cloud.normals = normals;
    const auto model = ObjectModel::from_point_cloud(cloud, test_options());
    ASSERT_TRUE(model->point_cloud_report() != nullptr);
    const PointCloudReport* report = model->point_cloud_report();
    EXPECT_TRUE(model->report().watertight);
    EXPECT_EQ(report->input_points, 8000u);
    EXPECT_EQ(report->points_used + report->outliers_removed, 8000u);
    EXPECT_EQ(report->normals_estimated, !with_normals);
    const double cell = report->grid_cell;
    // Projection onto local planes moves samples inward by ~r^2 / (4 R) (r the neighbourhood
    // radius, ~2.5 cells here): 0.11 cells measured.
    EXPECT_LT(report->distance_median, 0.15 * cell);
    EXPECT_LT(report->distance_p95, 0.3 * cell);
    EXPECT_NEAR(cell, 2.0 * radius / 48.0, 1e-4);
    for (int trial = 0; trial < 300; ++trial) {
      const Vector3d p = centre + test::random_point(rng, Vector3d::Constant(0.08));
      const double truth = (p - centre).norm() - radius;
      if (std::abs(truth) > 0.02) continue;  // the refiner's band
      EXPECT_NEAR(model->signed_distance(p), truth, 0.5 * cell) << p.transpose();
    }
    const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
    EXPECT_NEAR(model->mass_properties().volume, volume, 0.03 * volume);
  }
}

TEST(PointCloudObject, BoxCloudWithNoiseReconstructsTheBoxAwayFromEdges) {
  std::mt19937_64 rng(6);
  const Vector3d size(0.08, 0.06, 0.04);
  PointCloud cloud;
  std::vector<Vector3d> normals;
  sample_box(rng, size, 12000, cloud.points, normals);
  std::normal_distribution<double> noise(0.0, 0.001);
  for (Vector3d& p : cloud.points) p += Vector3d(noise(rng), noise(rng), noise(rng));
  const auto model = ObjectModel::from_point_cloud(cloud, test_options());
  EXPECT_TRUE(model->report().watertight);
  const PointCloudReport* report_pointer = model->point_cloud_report();
  ASSERT_TRUE(report_pointer != nullptr);
  const PointCloudReport& report = *report_pointer;
  // 1 mm noise per axis: points lie ~1 mm from the surface (the normal component's |N(0,1)|
  // median is 0.67 mm) and the surface averages over them.
  EXPECT_LT(report.distance_median, 1.0e-3);
  EXPECT_LT(report.distance_p95, 2.5e-3);
  // Away from edges and corners (more than 8 mm), within 1.5 mm of the analytic box.
  const Vector3d half = 0.5 * size;
  int checked = 0;
  for (int trial = 0; trial < 2000 && checked < 200; ++trial) {
    const Vector3d p = test::random_point(rng, half + Vector3d::Constant(0.01));
    const Vector3d to_faces = half - p.cwiseAbs();
    std::array<double, 3> sorted = {std::abs(to_faces[0]), std::abs(to_faces[1]), std::abs(to_faces[2])};
    std::sort(sorted.begin(), sorted.end());
    if (sorted[1] < 0.008 || sorted[0] > 0.006) continue;  // near one face only
    ++checked;
    EXPECT_NEAR(model->signed_distance(p), box_sdf(p, half), 1.5e-3) << p.transpose();
  }
  EXPECT_GT(checked, 50);
}

// One camera sees the upper half of a sphere: the reconstruction closes it, warns, and the
// seen side still follows the sphere.
TEST(PointCloudObject, SingleViewIsClosedAndWarned) {
  std::mt19937_64 rng(7);
  const double radius = 0.04;
  PointCloud cloud;
  std::vector<Vector3d> all, normals;
  sample_sphere(rng, Vector3d::Zero(), radius, 8000, all, normals);
  for (const Vector3d& p : all) {
    if (p.z() > 0.0) cloud.points.push_back(p);
  }
  cloud.viewpoints = {Vector3d(0.0, 0.0, 0.5)};
  const auto model = ObjectModel::from_point_cloud(cloud, test_options());
  EXPECT_TRUE(model->report().watertight);
  bool warned = false;
  for (const std::string& w : model->report().warnings) warned |= w.find("single view") != std::string::npos;
  EXPECT_TRUE(warned);
  for (int trial = 0; trial < 100; ++trial) {
    Vector3d u = test::random_direction(rng);
    u.z() = std::abs(u.z()) + 0.6;  // on the seen side, 30 degrees or more above the rim
    u.normalize();
    const Vector3d p = radius * u;
    EXPECT_LT(std::abs(model->signed_distance(p)), 0.75 * model->point_cloud_report()->grid_cell) << p.transpose();
  }
  EXPECT_LT(model->signed_distance(Vector3d(0.0, 0.0, 0.02)), 0.0);  // a solid under the cap
}

// The reconstruction of a full sphere with one viewpoint: it was refused as empty ("the normals may point inward").
TEST(PointCloudObject, FullSphereWithOneViewpointReconstructsTheSphere) {
  std::mt19937_64 rng(14);
  const double radius = 0.04;
  const Vector3d centre(0.0, 0.0, 0.05);
  PointCloud cloud;
  std::vector<Vector3d> normals;
  sample_sphere(rng, centre, radius, 8000, cloud.points, normals);
  cloud.viewpoints = {Vector3d(0.0, 0.0, 0.5)};
  const auto model = ObjectModel::from_point_cloud(cloud, test_options());
  EXPECT_TRUE(model->report().watertight);
  const PointCloudReport* report = model->point_cloud_report();
  ASSERT_TRUE(report != nullptr);
  const double cell = report->grid_cell;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d p = centre + radius * test::random_direction(rng);
    EXPECT_LT(std::abs(model->signed_distance(p)), 0.5 * cell) << p.transpose();
  }
  const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
  EXPECT_NEAR(model->mass_properties().volume, volume, 0.03 * volume);
}

// A can like YCB 005 (tomato soup): a cylinder whose lid lies `recess` below a rim `rim` wide,
// sampled by area with 1 mm noise and no normals or viewpoints. Propagating signs from the
// topmost point alone (the rule before) turned the lid inward across the thin rim, so the
// recess was filled (+3.7 % volume; the YCB can itself was refused as empty); the virtual
// cameras sign what they see and the rest is propagated from there.
TEST(PointCloudObject, CanWithRecessedLidWithoutViewpointsReconstructsTheCan) {
  std::mt19937_64 rng(15);
  const double radius = 0.033, height = 0.1, rim = 0.002, recess = 0.005;
  const double inner = radius - rim;
  const std::array<double, 5> area = {2.0 * std::numbers::pi * radius * height,                       // wall
                                      std::numbers::pi * (radius * radius - inner * inner),            // rim top
                                      2.0 * std::numbers::pi * inner * recess,                          // rim inside
                                      std::numbers::pi * inner * inner,                                 // lid
                                      std::numbers::pi * radius * radius};                              // bottom
  const double total = area[0] + area[1] + area[2] + area[3] + area[4];
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.001);
  PointCloud cloud;
  for (int i = 0; i < 60000; ++i) {
    double pick = unit(rng) * total;
    int part = 0;
    while (part < 4 && pick > area[part]) pick -= area[part++];
    const double angle = 2.0 * std::numbers::pi * unit(rng);
    const Vector3d radial(std::cos(angle), std::sin(angle), 0.0);
    Vector3d p;
    if (part == 0) p = radius * radial + height * unit(rng) * Vector3d::UnitZ();
    if (part == 1) p = std::sqrt(inner * inner + unit(rng) * (radius * radius - inner * inner)) * radial + height * Vector3d::UnitZ();
    if (part == 2) p = inner * radial + (height - recess * unit(rng)) * Vector3d::UnitZ();
    if (part == 3) p = inner * std::sqrt(unit(rng)) * radial + (height - recess) * Vector3d::UnitZ();
    if (part == 4) p = radius * std::sqrt(unit(rng)) * radial;
    cloud.points.push_back(p + Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  const auto model = ObjectModel::from_point_cloud(cloud, test_options());
  EXPECT_TRUE(model->report().watertight);
  const double volume = std::numbers::pi * radius * radius * height - std::numbers::pi * inner * inner * recess;
  EXPECT_NEAR(model->mass_properties().volume, volume, 0.03 * volume);
  // The wall, the lid and the bottom, away from the rim and the edges, within 1.5 mm.
  for (int trial = 0; trial < 100; ++trial) {
    const double angle = 2.0 * std::numbers::pi * unit(rng);
    const Vector3d radial(std::cos(angle), std::sin(angle), 0.0);
    const Vector3d on_wall = radius * radial + (0.01 + 0.08 * unit(rng)) * Vector3d::UnitZ();
    const Vector3d on_lid = 0.8 * inner * std::sqrt(unit(rng)) * radial + (height - recess) * Vector3d::UnitZ();
    const Vector3d on_bottom = 0.8 * radius * std::sqrt(unit(rng)) * radial;
    for (const Vector3d& p : {on_wall, on_lid, on_bottom}) EXPECT_LT(std::abs(model->signed_distance(p)), 1.5e-3) << p.transpose();
  }
}

TEST(PointCloudObject, BadInputNamesTheFieldAndTheReason) {
  std::mt19937_64 rng(8);
  PointCloud good;
  std::vector<Vector3d> normals;
  sample_sphere(rng, Vector3d::Zero(), 0.05, 500, good.points, normals);
  auto expect_error = [](const PointCloud& cloud, const PointCloudOptions& options, const std::string& needle) {
    try {
      ObjectModel::from_point_cloud(cloud, options);
      ADD_FAILURE() << "no error; expected one containing '" << needle << "'";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    }
  };
  const PointCloudOptions options;
  expect_error(PointCloud{}, options, "points is empty");
  PointCloud few;
  few.points.assign(good.points.begin(), good.points.begin() + 50);
  expect_error(few, options, "fewer than the 100");
  PointCloud nan = good;
  nan.points[17].y() = std::numeric_limits<double>::quiet_NaN();
  expect_error(nan, options, "points[17] is not finite");
  PointCloud far = good;
  far.points[3].x() = 2e4;
  expect_error(far, options, "points[3]");
  PointCloud millimetres = good;
  for (Vector3d& p : millimetres.points) p *= 1000.0;
  expect_error(millimetres, options, "outside [0.001, 10] m");
  PointCloud one_point = good;
  for (Vector3d& p : one_point.points) p = Vector3d(0.1, 0.2, 0.3);
  expect_error(one_point, options, "outside [0.001, 10] m");
  PointCloud wrong_normals = good;
  wrong_normals.normals.assign(10, Vector3d::UnitZ());
  expect_error(wrong_normals, options, "normals has 10 entries");
  PointCloud zero_normal = good;
  zero_normal.normals = normals;
  zero_normal.normals[4].setZero();
  expect_error(zero_normal, options, "normals[4]");
  PointCloud huge_normal = good;  // finite components whose norm overflows to inf
  huge_normal.normals = normals;
  huge_normal.normals[5] = Vector3d::Constant(1e300);
  expect_error(huge_normal, options, "normals[5]");
  PointCloud bad_view = good;
  bad_view.viewpoints = {Vector3d::Constant(std::numeric_limits<double>::infinity())};
  expect_error(bad_view, options, "viewpoints[0]");
  PointCloud bad_index = good;
  bad_index.viewpoints = {Vector3d::UnitZ()};
  bad_index.view_of_point.assign(good.points.size(), 0);
  bad_index.view_of_point[9] = 1;
  expect_error(bad_index, options, "view_of_point[9] = 1 names no viewpoint");
  PointCloudOptions too_many;
  too_many.max_points = 400;
  expect_error(good, too_many, "more than max_points");
  PointCloudOptions resolution;
  resolution.grid_resolution = 10000;
  expect_error(good, resolution, "grid_resolution");
  PointCloudOptions neighbours;
  neighbours.neighbours = 1;
  expect_error(good, neighbours, "neighbours");
}

}  // namespace
}  // namespace frogger
