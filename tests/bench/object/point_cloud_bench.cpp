// Registration time of point-cloud objects (issue 16): uniform samples of a sphere of radius
// 5 cm (optionally noisy), reconstructed on one thread; prints points, times and the report.
// Usage: point_cloud_bench [points=100000] [noise_mm=0] [repeats=3] [grid_resolution=64]
//                          [viewpoints=0]
// viewpoints=1 gives six cameras 0.5 m out along the axes (normals signed toward the nearest),
// 0 none (signs propagated over the neighbour graph). Wall time and this thread's CPU time
// (the machine is shared: CPU time is the steadier figure).

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <ctime>

#include "object/object_model.hpp"

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
  const double noise = (argc > 2 ? std::atof(argv[2]) : 0.0) * 1e-3;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  frogger::PointCloudOptions options;
  std::vector<Eigen::Vector3d> cloud_viewpoints;
  if (argc > 4) options.grid_resolution = std::atoi(argv[4]);
  if (argc > 5 && std::atoi(argv[5]) != 0) {
    for (int axis = 0; axis < 3; ++axis) {
      cloud_viewpoints.push_back(0.5 * Eigen::Vector3d::Unit(axis));
      cloud_viewpoints.push_back(-0.5 * Eigen::Vector3d::Unit(axis));
    }
  }
  std::mt19937_64 rng(42);
  std::normal_distribution<double> gauss(0.0, 1.0);
  frogger::PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d u = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    cloud.points.push_back(0.05 * u + noise * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)));
  }
  cloud.viewpoints = cloud_viewpoints;
  auto cpu_seconds = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  double best = 1e30;
  double best_cpu = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    const auto model = frogger::ObjectModel::from_point_cloud(cloud, options);
    const double cpu = cpu_seconds() - cpu_start;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, seconds);
    best_cpu = std::min(best_cpu, cpu);
    const frogger::PointCloudReport& report = *model->point_cloud_report();
    std::printf("points %zu noise %.1f mm grid %d: total %.3f s (CPU %.3f s; reconstruction %.3f s), used %zu, "
                "triangles %zu, watertight %d, distance median %.3f mm p95 %.3f mm, memory %.1f MB\n",
                n, noise * 1e3, options.grid_resolution, seconds, cpu, report.reconstruction_seconds, report.points_used,
                model->report().triangle_count, model->report().watertight ? 1 : 0, report.distance_median * 1e3,
                report.distance_p95 * 1e3, static_cast<double>(model->memory_bytes()) / 1e6);
  }
  std::printf("best of %d: %.3f s wall, %.3f s CPU\n", repeats, best, best_cpu);
  return 0;
}
