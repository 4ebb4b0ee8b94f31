#pragma once
// ModelRegistry: the server's cache of immutable robot and object models, content addressed.
//   * A registered model's id is the SHA-256 of its canonical inputs (model_ids below), so
//     registering the same content twice is free and every replica agrees on the id.
//   * Concurrent registrations of the same content build the model once (single flight).
//   * Registered models share one memory budget and are evicted least recently used first;
//     built-in models (assets/) are pinned under readable names and never evicted.
// Models are shared as std::shared_ptr<const T>: an evicted model lives on for the requests
// still holding it.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "memory_estimates.hpp"
#include "model_cache.hpp"
#include "object/depth_image.hpp"
#include "object/object_model.hpp"
#include "object/point_cloud.hpp"
#include "object/primitive.hpp"
#include "object/primitive_mesh.hpp"
#include "robot/robot_model.hpp"

namespace frogger::server {

/// A registration stopped because its client cancelled or its deadline passed (the service
/// answers CANCELLED or DEADLINE_EXCEEDED). Nothing is cached.
class RegistrationCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Polled between the build stages of a registration: true stops it (RegistrationCancelled).
using CancelCheck = std::function<bool()>;

/// What RegisterRobot receives: URDF text, hand spec JSON text and the referenced mesh files.
struct RobotSource {
  std::string urdf;
  std::string hand_spec;
  /// (filename as written in the URDF, file bytes); any order.
  std::vector<std::pair<std::string, std::string>> meshes;
};

/// One mesh file: its bytes, its format hint (extension) and the scale to metres.
struct MeshFileSource {
  std::string bytes;
  std::string format;
  double scale = 1.0;
};

/// A mesh object, optionally with a convex decomposition for the physics check.
struct MeshObjectSource : MeshFileSource {
  std::vector<MeshFileSource> convex_pieces;
};

/// An observed object: a point cloud in O and how to reconstruct it.
struct PointCloudObjectSource {
  PointCloud cloud;
  PointCloudOptions options;
};

/// Depth images (their world frame W becomes O), an optional crop box in W, and the options.
struct DepthObjectSource {
  std::vector<DepthView> views;
  std::optional<AxisAlignedBox> crop;
  PointCloudOptions options;
};

using ObjectSource = std::variant<MeshObjectSource, Primitive, PointCloudObjectSource, DepthObjectSource>;

/// The content id of a robot: sha256 over URDF, hand spec and the (filename, bytes) pairs
/// sorted by filename.
std::string robot_content_id(const RobotSource& source);
/// The content id of an object: sha256 over (bytes, normalized format, scale) — and each convex
/// piece's, when there are any — over the primitive's shape and dimensions, or over the point
/// cloud's (depth images') values and the reconstruction options.
std::string object_content_id(const ObjectSource& source);

/// Estimated resident bytes of a robot model (links, joints, collision hulls and their FCL
/// copies). RobotModel has no memory_bytes() of its own yet.
std::size_t estimate_memory_bytes(const RobotModel& robot);

struct CachedRobot {
  std::string id;
  RobotModelPtr model;
  bool builtin = false;
  std::size_t memory_bytes = 0;
};

struct CachedObject {
  std::string id;
  std::shared_ptr<const ObjectModel> model;
  std::string name;  ///< built-in name, or "mesh"/"sphere"/"box"/... for registered objects
  bool builtin = false;
  std::size_t memory_bytes = 0;
  /// The convex pieces registered with a mesh (their vertices), or those of a non-convex
  /// built-in; empty: the physics check uses the primitive or the mesh's hull. Never null.
  std::shared_ptr<const std::vector<ConvexPiece>> convex_pieces =
      std::make_shared<const std::vector<ConvexPiece>>();
};

template <typename Entry>
struct Registration {
  Entry entry;
  bool already_registered = false;  ///< true: nothing was built
};

class ModelRegistry final : public MemoryBudget {
 public:
  using Stats = ModelCache<std::variant<CachedRobot, CachedObject>>::Stats;

  /// `budget_bytes` bounds the estimated bytes of the registered (non built-in) models.
  explicit ModelRegistry(std::size_t budget_bytes);

  /// Builds (or finds) the robot. Throws InputError (bad URDF, hand spec or missing mesh) with
  /// the engine's message, CacheBudgetError when the model is larger than the whole budget or
  /// what is in use (registrations in flight, models and scenes in use) leaves no room for its
  /// build, RegistrationCancelled when `cancelled` turns true between build stages.
  Registration<CachedRobot> register_robot(const RobotSource& source, const CancelCheck& cancelled = {});
  /// Builds (or finds) the object in stages (parse, then the model, then each convex piece),
  /// reserving first the parse's estimated memory and, once the mesh's counts are known, its
  /// estimated built size: a mesh whose model (with the FCL BVH every scene of it builds) would
  /// exceed the budget is refused before the expensive build. Throws InputError (unreadable
  /// mesh, bad dimensions, ...), CacheBudgetError or RegistrationCancelled as register_robot.
  Registration<CachedObject> register_object(const ObjectSource& source, const CancelCheck& cancelled = {});

  /// The model with this id (content id or built-in name), or nothing (NOT_FOUND upstream).
  std::optional<CachedRobot> find_robot(const std::string& id);
  std::optional<CachedObject> find_object(const std::string& id);

  /// Pins a built-in model under its readable name.
  void add_builtin_robot(const std::string& name, RobotModelPtr model);
  /// `convex_pieces`: its exact decomposition for the physics check when it is not convex.
  void add_builtin_object(const std::string& name, std::shared_ptr<const ObjectModel> model,
                          std::vector<ConvexPiece> convex_pieces = {});

  /// Cached models: built-ins first, then registered ones from the most recently used.
  std::vector<CachedRobot> robots() const;
  std::vector<CachedObject> objects() const;

  Stats stats() const { return cache_.stats(); }
  std::size_t budget_bytes() const override { return cache_.budget_bytes(); }

  // MemoryBudget: memory derived from the models (scenes, workspaces) shares the budget.
  bool charge(std::size_t bytes) override { return cache_.charge(bytes); }
  void discharge(std::size_t bytes) override { cache_.discharge(bytes); }

  /// Called (outside any lock) when a registration does not fit: frees one unit of derived
  /// memory nobody uses (SceneCache::evict_one_unused), false when there is none. Set before
  /// serving.
  void set_reclaimer(std::function<bool()> reclaim) { reclaim_ = std::move(reclaim); }

 private:
  ModelCache<std::variant<CachedRobot, CachedObject>> cache_;
  std::function<bool()> reclaim_;
};

}  // namespace frogger::server
