// Signed distance + gradient + Hessian on a ~50k-triangle mesh (the YCB hammer's watertight
// reconstruction when ../shared is present, else a generated ellipsoid of that size), our BVH
// vs FCL's BVH distance to a tiny sphere, the winding-number sign of a raw scan, and
// preprocessing time and memory.
//
//   object_sdf_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>

#include <filesystem>
#include <memory>
#include <random>
#include <vector>

#include "object/object_model.hpp"
#include "object/primitive_mesh.hpp"

namespace frogger {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

const fs::path kHammerClean = fs::path(FROGGER_SHARED_DIR) / "ycb/048_hammer/048_hammer_clean.obj";
const fs::path kHammerRaw = fs::path(FROGGER_SHARED_DIR) / "ycb/048_hammer/048_hammer.obj";

TriangleMesh benchmark_mesh() {
  if (fs::exists(kHammerClean)) {
    return ObjectModel::from_file(kHammerClean)->mesh();
  }
  // ~50k triangles: 0.95 mm edges on a hand-sized ellipsoid.
  return tessellate(Primitive::ellipsoid(Vector3d(0.09, 0.03, 0.025)), 0.00095);
}

const ObjectModel& model() {
  static const std::shared_ptr<const ObjectModel> instance =
      ObjectModel::from_mesh(benchmark_mesh(), "benchmark mesh");
  return *instance;
}

enum class PointSet { kNearSurface, kFar, kRandom };

std::vector<Vector3d> points(const ObjectModel& m, PointSet set) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const AxisAlignedBox& box = m.bounding_box();
  const Vector3d centre = 0.5 * (box.lower + box.upper);
  const Vector3d half = 0.5 * (box.upper - box.lower);
  std::vector<Vector3d> result;
  const auto& vertices = m.mesh().vertices;
  std::uniform_int_distribution<std::size_t> pick(0, vertices.size() - 1);
  for (int i = 0; i < 4096; ++i) {
    const Vector3d u(unit(rng), unit(rng), unit(rng));
    switch (set) {
      case PointSet::kNearSurface: result.push_back(vertices[pick(rng)] + 0.001 * u); break;
      case PointSet::kFar: result.push_back(centre + 3.0 * half.norm() * u.normalized()); break;
      case PointSet::kRandom: result.push_back(centre + 1.2 * half.cwiseProduct(u)); break;
    }
  }
  return result;
}

void BM_Query(benchmark::State& state, PointSet set, HessianMethod method) {
  const ObjectModel& m = model();
  const std::vector<Vector3d> q = points(m, set);
  std::mt19937_64 rng(5);
  SdfQueryOptions options;
  options.hessian = method;
  options.rng = &rng;
  SdfResult result;
  std::size_t i = 0;
  for (auto _ : state) {
    m.query(q[i++ & 4095], options, result);
    benchmark::DoNotOptimize(result);
  }
  state.counters["triangles"] = static_cast<double>(m.report().triangle_count);
}
BENCHMARK_CAPTURE(BM_Query, near_smooth, PointSet::kNearSurface, HessianMethod::kSmooth);
BENCHMARK_CAPTURE(BM_Query, far_smooth, PointSet::kFar, HessianMethod::kSmooth);
BENCHMARK_CAPTURE(BM_Query, random_smooth, PointSet::kRandom, HessianMethod::kSmooth);
BENCHMARK_CAPTURE(BM_Query, near_paper, PointSet::kNearSurface, HessianMethod::kPaper);
BENCHMARK_CAPTURE(BM_Query, near_none, PointSet::kNearSurface, HessianMethod::kNone);

// The library route: FCL's OBBRSS BVH, distance (with nearest points) to a 1 nm sphere.
void BM_FclClosestPoint(benchmark::State& state, PointSet set) {
  const ObjectModel& m = model();
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  for (const Eigen::Vector3i& f : m.mesh().faces) triangles.emplace_back(f[0], f[1], f[2]);
  bvh->beginModel();
  bvh->addSubModel(m.mesh().vertices, triangles);
  bvh->endModel();
  const fcl::Sphered probe(1e-9);
  const std::vector<Vector3d> q = points(m, set);
  fcl::DistanceRequestd request(true);
  std::size_t i = 0;
  double checksum = 0.0;
  for (auto _ : state) {
    fcl::DistanceResultd result;
    fcl::Transform3d X_OQ = fcl::Transform3d::Identity();
    X_OQ.translation() = q[i++ & 4095];
    fcl::distance(bvh.get(), fcl::Transform3d::Identity(), &probe, X_OQ, request, result);
    checksum += result.min_distance;
  }
  benchmark::DoNotOptimize(checksum);
}
BENCHMARK_CAPTURE(BM_FclClosestPoint, near, PointSet::kNearSurface);
BENCHMARK_CAPTURE(BM_FclClosestPoint, far, PointSet::kFar);
BENCHMARK_CAPTURE(BM_FclClosestPoint, random, PointSet::kRandom);

void BM_OwnBvhClosestPoint(benchmark::State& state, PointSet set) {
  const ObjectModel& m = model();
  const std::vector<Vector3d> q = points(m, set);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.mesh_field()->bvh().closest_point(q[i++ & 4095]));
  }
}
BENCHMARK_CAPTURE(BM_OwnBvhClosestPoint, near, PointSet::kNearSurface);
BENCHMARK_CAPTURE(BM_OwnBvhClosestPoint, far, PointSet::kFar);
BENCHMARK_CAPTURE(BM_OwnBvhClosestPoint, random, PointSet::kRandom);

// Raw (non-watertight) scan: the sign comes from the hierarchical winding number.
void BM_RawScanQuery(benchmark::State& state) {
  if (!fs::exists(kHammerRaw)) {
    state.SkipWithError("no ../shared/ycb/048_hammer/048_hammer.obj");
    return;
  }
  static const auto raw = ObjectModel::from_file(kHammerRaw);
  const std::vector<Vector3d> q = points(*raw, PointSet::kNearSurface);
  SdfResult result;
  std::size_t i = 0;
  for (auto _ : state) {
    raw->query(q[i++ & 4095], {}, result);
    benchmark::DoNotOptimize(result);
  }
  state.counters["triangles"] = static_cast<double>(raw->report().triangle_count);
}
BENCHMARK(BM_RawScanQuery);

void BM_Preprocess(benchmark::State& state) {
  const TriangleMesh mesh = benchmark_mesh();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto built = ObjectModel::from_mesh(mesh, "benchmark mesh");
    bytes = built->memory_bytes();
    benchmark::DoNotOptimize(built);
  }
  state.counters["memory_MiB"] = static_cast<double>(bytes) / (1024.0 * 1024.0);
  state.counters["triangles"] = static_cast<double>(mesh.faces.size());
}
BENCHMARK(BM_Preprocess)->Unit(benchmark::kMillisecond);

void BM_LoadAndPreprocessFile(benchmark::State& state) {
  if (!fs::exists(kHammerClean)) {
    state.SkipWithError("no ../shared/ycb/048_hammer/048_hammer_clean.obj");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(ObjectModel::from_file(kHammerClean));
}
BENCHMARK(BM_LoadAndPreprocessFile)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace frogger

BENCHMARK_MAIN();
