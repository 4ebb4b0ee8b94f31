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
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "model_cache.hpp"
#include "object/object_model.hpp"
#include "object/primitive.hpp"
#include "object/primitive_mesh.hpp"
#include "robot/robot_model.hpp"

namespace frogger::server {

/// A model that cannot fit the cache budget (alone, or next to the registrations in flight).
/// The service answers RESOURCE_EXHAUSTED with the message, which states the budget.
class CacheBudgetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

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

using ObjectSource = std::variant<MeshObjectSource, Primitive>;

/// The content id of a robot: sha256 over URDF, hand spec and the (filename, bytes) pairs
/// sorted by filename.
std::string robot_content_id(const RobotSource& source);
/// The content id of an object: sha256 over (bytes, normalized format, scale) — and each convex
/// piece's, when there are any — or over the primitive's shape and dimensions.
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

class ModelRegistry {
 public:
  using Stats = ModelCache<std::variant<CachedRobot, CachedObject>>::Stats;

  /// `budget_bytes` bounds the estimated bytes of the registered (non built-in) models.
  explicit ModelRegistry(std::size_t budget_bytes);

  /// Builds (or finds) the robot. Throws InputError (bad URDF, hand spec or missing mesh) with
  /// the engine's message, CacheBudgetError when the model is larger than the whole budget or
  /// the registrations in flight leave no room for its upload.
  Registration<CachedRobot> register_robot(const RobotSource& source);
  /// Builds (or finds) the object. Throws InputError (unreadable mesh, bad dimensions, ...) or
  /// CacheBudgetError as register_robot.
  Registration<CachedObject> register_object(const ObjectSource& source);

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
  std::size_t budget_bytes() const { return cache_.budget_bytes(); }

 private:
  ModelCache<std::variant<CachedRobot, CachedObject>> cache_;
};

}  // namespace frogger::server
