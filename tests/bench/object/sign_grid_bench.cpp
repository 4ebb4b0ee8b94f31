// Cost of the sign of a raw scan per query, and of building its SignGrid: the hierarchical
// winding number alone vs the grid (32 and 64 cells per axis) with the winding-number fallback,
// and the whole signed distance with and without the grid, on the same points (uniform in a
// 0-20 mm band around the surface: where the sphere-cover queries of the link-object pairs
// lie). The variants run interleaved, round after round, and each reports its fastest round,
// so load on a shared machine hits them alike.
//
//   sign_grid_bench [MESH=../shared/ycb/016_pear/016_pear.obj] [ROUNDS=5] [POINTS=20000]

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "object/mesh_distance_field.hpp"
#include "object/object_model.hpp"
#include "object/sign_grid.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using Eigen::Vector3d;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(FROGGER_SHARED_DIR) + "/ycb/016_pear/016_pear.obj";
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 5;
  const int count = argc > 3 ? std::atoi(argv[3]) : 20000;
  if (rounds < 1 || count < 1) {
    std::cerr << "sign_grid_bench: ROUNDS and POINTS must be positive\n";
    return 2;
  }
  try {
    const auto model = frogger::ObjectModel::from_file(path);
    const frogger::MeshDistanceField& field = *model->mesh_field();
    if (field.watertight()) {
      std::cerr << path << ": watertight (pseudonormal sign), no sign grid to measure\n";
      return 2;
    }
    const frogger::MeshDistanceField no_grid(field.mesh(), false, frogger::MeshDistanceField::SignGridUse::kNever);
    const frogger::WindingNumberField& winding = field.winding_field();

    std::vector<frogger::SignGrid> grids;
    for (const int cells : {32, 64}) {
      frogger::SignGridSettings settings;
      settings.max_cells_per_axis = cells;
      const auto start = Clock::now();
      grids.emplace_back(field.bvh(), winding, settings);
      const frogger::SignGrid& g = grids.back();
      std::cout << "grid " << cells << ": " << g.cells().transpose() << " cells of " << 1e3 * g.cell_size()
                << " mm, " << 100.0 * g.decided_fraction() << " % decided, " << g.memory_bytes() / 1024
                << " KiB, built in " << 1e3 * seconds_since(start) << " ms (" << g.build_closest_queries()
                << " closest-point queries, " << g.build_winding_evaluations() << " winding numbers)\n";
    }

    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<Vector3d> points;
    points.reserve(static_cast<std::size_t>(count));
    const auto& vertices = field.mesh().vertices;
    for (int i = 0; i < count; ++i) {
      const Vector3d v = vertices[static_cast<std::size_t>(rng() % vertices.size())];
      const Vector3d direction = Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      points.push_back(v + 0.02 * unit(rng) * direction);
    }
    for (const frogger::SignGrid& g : grids) {
      int decided = 0;
      for (const Vector3d& p : points) decided += g.sign(p) != 0;
      std::cout << "grid " << g.cells().maxCoeff() << " answers " << 100.0 * decided / count
                << " % of the points\n";
    }

    // Variants: 0 winding number, 1 grid 32 + fallback, 2 grid 64 + fallback, 3 signed distance
    // without grid, 4 signed distance with the model's grid (64).
    const char* names[] = {"sign: winding number", "sign: grid 32 + fallback", "sign: grid 64 + fallback",
                           "signed distance, no grid", "signed distance, grid 64"};
    std::vector<double> best(5, std::numeric_limits<double>::infinity());
    double sink = 0.0;
    for (int r = 0; r < rounds; ++r) {
      for (int v = 0; v < 5; ++v) {
        const auto start = Clock::now();
        for (const Vector3d& p : points) {
          switch (v) {
            case 0: sink += std::abs(winding.evaluate(p)) >= 0.5 ? 1.0 : 0.0; break;
            case 1:
            case 2: {
              const int s = grids[static_cast<std::size_t>(v - 1)].sign(p);
              sink += s != 0 ? (s < 0 ? 1.0 : 0.0) : (std::abs(winding.evaluate(p)) >= 0.5 ? 1.0 : 0.0);
              break;
            }
            case 3: sink += no_grid.signed_distance(p); break;
            default: sink += field.signed_distance(p); break;
          }
        }
        best[static_cast<std::size_t>(v)] = std::min(best[static_cast<std::size_t>(v)], seconds_since(start));
      }
    }
    for (int v = 0; v < 5; ++v) {
      std::cout << names[v] << ": " << 1e6 * best[static_cast<std::size_t>(v)] / count
                << " us per query (fastest of " << rounds << " rounds)\n";
    }
    std::cout << "(checksum " << sink << ")\n";
  } catch (const frogger::InputError& e) {
    std::cerr << "sign_grid_bench: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
