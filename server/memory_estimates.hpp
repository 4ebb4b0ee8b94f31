#pragma once
// Byte estimates of everything the server caches or pools per model and per scene, all charged
// to the one --cache-mb budget (ModelCache). Each estimate counts the arrays a structure owns
// from its element counts and sizes; tests/bench/server/bench_object_memory compares them with
// the heap the structures really take (see server/README.md, Memory).

#include <cstddef>
#include <stdexcept>
#include <string>

#include "refine/refine_scene.hpp"

namespace frogger::server {

/// Something that does not fit the memory budget (--cache-mb), alone or next to what is in use.
/// The service answers RESOURCE_EXHAUSTED with the message, which states the budget.
/// `retryable` is false for something larger than the whole budget: retrying cannot help, so
/// the answer carries no google.rpc.RetryInfo.
class CacheBudgetError : public std::runtime_error {
 public:
  explicit CacheBudgetError(const std::string& message, bool retryable = true)
      : std::runtime_error(message), retryable_(retryable) {}
  bool retryable() const { return retryable_; }

 private:
  bool retryable_;
};

/// The one memory budget of a server (--cache-mb), as the caches of derived data see it.
class MemoryBudget {
 public:
  virtual ~MemoryBudget() = default;
  /// Charges `bytes`, evicting cached models not in use to make room; false (nothing charged)
  /// when they cannot fit.
  virtual bool charge(std::size_t bytes) = 0;
  virtual void discharge(std::size_t bytes) = 0;
  virtual std::size_t budget_bytes() const = 0;
};

/// "12.3 MiB".
std::string mebibytes(std::size_t bytes);
/// "the server's memory budget (--cache-mb: 64.0 MiB)".
std::string budget_text(std::size_t budget_bytes);

/// ObjectModel::memory_bytes() of a mesh read as `vertices` and `triangles`, before it is
/// built: the mesh, its normals, the closest-point BVH and its winding-number dipoles (one per
/// node, at most one node per triangle), with duplicate vertices merged to at most one per
/// triangle. 1.3 times the real size on the meshes bench_object_memory measures; used to refuse
/// a mesh before its build, while the cached entry is charged its real memory_bytes().
std::size_t estimate_mesh_object_bytes(std::size_t vertices, std::size_t triangles);

/// What a mesh registration holds at its high point while it builds: the parsed soup, the
/// model being built and the edge list of the pseudonormals.
std::size_t estimate_mesh_build_peak_bytes(std::size_t vertices, std::size_t triangles);

/// While a mesh is parsed (before its counts are known): assimp's scene and the soup read from
/// it, as a multiple of the upload (the worst measured format, text OBJ, takes 14 times).
std::size_t estimate_mesh_parse_bytes(std::size_t upload_bytes);

/// The FCL BVH a scene builds of a mesh object (CollisionScene::object_geometry): known from
/// the counts before any scene exists, so that registration can refuse a mesh whose scenes
/// could never fit.
std::size_t estimate_object_bvh_bytes(std::size_t vertices, std::size_t triangles);

/// A scene's own memory (RefineScene and its CollisionScene: pairs, per-shape samples and
/// sphere covers, the object's FCL BVH), without the robot and object models it shares.
std::size_t scene_memory_bytes(const RefineScene& scene);

/// One pooled SceneWorkspace of `scene` (RefineWorkspace: problem, validator, collision
/// evaluators, LP and solver state; KinematicsData; the Generate sampler workspace).
std::size_t workspace_memory_bytes(const RefineScene& scene);

/// The scene's heuristic sampler (built on its first Generate).
std::size_t sampler_memory_bytes(const RefineScene& scene);

}  // namespace frogger::server
