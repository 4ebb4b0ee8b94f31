// Registry memory of one cached mesh object: registers a mesh file (default: the 50k-triangle
// YCB hammer under ../shared) in a ModelRegistry and prints ObjectModel::memory_bytes, the
// triangle count and the build time.
//   bench_object_memory [mesh path]
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "model_registry.hpp"

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(FROGGER_SHARED_DIR) + "/ycb/048_hammer/048_hammer_clean.obj";
  if (!std::filesystem::exists(path)) {
    std::cerr << "bench_object_memory: " << path << " does not exist\n";
    return 2;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  frogger::server::ModelRegistry registry(std::size_t{8} << 30);
  frogger::server::MeshObjectSource source;
  source.bytes = bytes.str();
  source.format = std::filesystem::path(path).extension().string().substr(1);
  const auto start = std::chrono::steady_clock::now();
  const auto registration = registry.register_object(source);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& model = *registration.entry.model;
  std::cout << path << ": " << model.report().triangle_count << " triangles, " << model.report().vertex_count
            << " vertices, memory_bytes " << model.memory_bytes() << " (" << model.memory_bytes() / (1024.0 * 1024.0)
            << " MiB; registry estimate " << registration.entry.memory_bytes << "), built in " << seconds << " s\n";
  return 0;
}
