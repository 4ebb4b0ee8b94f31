// The memory the server charges to --cache-mb, estimate versus measurement, for one mesh object:
//   1. the registered ObjectModel (ModelRegistry's estimate vs the heap it took),
//   2. the peak while it builds (what a registration in flight reserves vs the heap's high
//      point during the build, sampled by a second thread),
//   3. a scene of it with a built-in robot (ScenePool: CollisionScene, FCL BVH, sphere covers),
//   4. one pooled workspace of that scene, and the heuristic sampler.
// "heap" is glibc's mallinfo2 in-use bytes (small blocks + mmapped blocks), measured in this
// single-threaded process around each step; RSS is /proc/self/statm. An estimate that is lower
// than the heap by more than a few per cent would let the server outgrow --cache-mb.
//   bench_object_memory [mesh path] [robot name]
// (default: the 50k-triangle YCB hammer under ../shared and the built-in allegro_rh)
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "engine_candidate_solver.hpp"
#include "memory_estimates.hpp"
#include "model_registry.hpp"
#include "object/mesh_loading.hpp"
#include "refine/refine_scene.hpp"
#include "robot/builtin_robots.hpp"
#include "scene_pool.hpp"

namespace {

std::size_t heap_bytes() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
}

std::size_t rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

double mib(std::size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

void row(const char* what, std::size_t estimate, long long heap, long long rss) {
  std::printf("%-34s estimate %8.2f MiB  heap %8.2f MiB  rss %8.2f MiB  estimate/heap %.2f\n", what,
              mib(estimate), static_cast<double>(heap) / 1048576.0, static_cast<double>(rss) / 1048576.0,
              heap > 0 ? static_cast<double>(estimate) / static_cast<double>(heap) : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace frogger::server;
  const std::string path = argc > 1 ? argv[1] : std::string(FROGGER_SHARED_DIR) + "/ycb/048_hammer/048_hammer_clean.obj";
  const std::string robot_name = argc > 2 ? argv[2] : "allegro_rh";
  if (!std::filesystem::exists(path)) {
    std::cerr << "bench_object_memory: " << path << " does not exist\n";
    return 2;
  }
  mallopt(M_MMAP_THRESHOLD, 1 << 20);  // fixed, so that runs compare
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const frogger::RobotModelPtr robot = frogger::load_builtin_robot(robot_name);
  ModelRegistry registry(std::size_t{8} << 30);
  MeshObjectSource source;
  source.bytes = bytes.str();
  source.format = std::filesystem::path(path).extension().string().substr(1);

  // The parse alone (assimp and the soup it yields), with the heap's high point sampled.
  std::atomic<bool> building{true};
  std::atomic<std::size_t> peak{0};
  const auto sample_peak = [&] {
    while (building) {
      const std::size_t now = heap_bytes();
      if (now > peak) peak = now;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  };
  {
    const std::size_t heap_before = heap_bytes();
    std::thread sampler(sample_peak);
    frogger::MeshLoadOptions load;
    const auto parse_start = std::chrono::steady_clock::now();
    const frogger::TriangleMesh soup = frogger::read_mesh_bytes(source.bytes, source.format, load);
    const double parse_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - parse_start).count();
    building = false;
    sampler.join();
    std::printf("parse: %.2f s (%zu bytes)\n", parse_s, source.bytes.size());
    row("parse peak (estimate_mesh_parse_bytes)", estimate_mesh_parse_bytes(source.bytes.size()),
        static_cast<long long>(peak.load() - heap_before), 0);
  }
  building = true;
  peak = 0;

  // 1 + 2: the registration, with the heap's high point sampled meanwhile.
  const std::size_t heap0 = heap_bytes();
  const std::size_t rss0 = rss_bytes();
  std::thread sampler(sample_peak);
  const auto start = std::chrono::steady_clock::now();
  const auto registration = registry.register_object(source);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  building = false;
  sampler.join();
  const auto& model = *registration.entry.model;
  std::printf("%s: %zu triangles, %zu vertices, built in %.2f s\n", path.c_str(), model.report().triangle_count,
              model.report().vertex_count, seconds);
  row("object model (cached)", registration.entry.memory_bytes,
      static_cast<long long>(heap_bytes() - heap0), static_cast<long long>(rss_bytes() - rss0));
  row("model from counts (vs memory_bytes)",
      estimate_mesh_object_bytes(model.report().input_vertex_count, model.report().input_triangle_count),
      static_cast<long long>(model.memory_bytes()), 0);
  const std::size_t reserved =
      std::max(estimate_mesh_parse_bytes(source.bytes.size()),
               estimate_mesh_build_peak_bytes(model.report().input_vertex_count, model.report().input_triangle_count));
  row("registration peak (reserved - upload)", reserved, static_cast<long long>(peak.load() - heap0), 0);

  // 3: a scene of it (what SceneCache charges).
  const std::size_t heap1 = heap_bytes();
  const std::size_t rss1 = rss_bytes();
  const frogger::RefineOptions options = to_engine_options(RefineSettings{});
  auto pool = std::make_shared<ScenePool>(
      frogger::RefineScene::create(robot, registration.entry.model, frogger::table_object_pose(model), options));
  std::printf("robot %s: nq %d, links %zu, collision shapes %zu, constraints (pairs) %d, contacts %d\n",
              robot_name.c_str(), robot->nq(), robot->links().size(), pool->scene()->collision_scene()->shapes().size(),
              pool->scene()->collision_scene()->num_constraints(), pool->scene()->num_contacts());
  row("scene (collision scene, FCL BVH)", scene_memory_bytes(*pool->scene()),
      static_cast<long long>(heap_bytes() - heap1), static_cast<long long>(rss_bytes() - rss1));

  // 4: workspaces (several, so that one-time allocations average out) and the sampler.
  constexpr int kWorkspaces = 4;
  const std::size_t heap2 = heap_bytes();
  const std::size_t rss2 = rss_bytes();
  {
    std::vector<ScenePool::Lease> leases;
    for (int i = 0; i < kWorkspaces; ++i) {
      leases.push_back(pool->borrow());
      leases.back()->sampler.emplace(*robot);
    }
  }
  row("workspace (each, with sampler ws)", workspace_memory_bytes(*pool->scene()),
      static_cast<long long>(heap_bytes() - heap2) / kWorkspaces,
      static_cast<long long>(rss_bytes() - rss2) / kWorkspaces);
  const std::size_t heap3 = heap_bytes();
  (void)pool->sampler();
  row("heuristic sampler", sampler_memory_bytes(*pool->scene()), static_cast<long long>(heap_bytes() - heap3), 0);
  return 0;
}
