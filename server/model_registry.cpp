#include "model_registry.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <utility>

#include "common/error.hpp"
#include "content_hash.hpp"
#include "object/mesh_loading.hpp"
#include "robot/convex_hull.hpp"

namespace frogger::server {

namespace {

// Cache keys keep robots and objects apart even if a built-in robot and object shared a name.
std::string robot_key(const std::string& id) { return "robot/" + id; }
std::string object_key(const std::string& id) { return "object/" + id; }

// The convex pieces sent with a mesh, their vertices as read (the simulator takes their hulls;
// kept in file order so that a client simulating the same files in-process gets the same
// numbers). qhull checks each: fewer than four non-coplanar points could not be collided.
std::vector<ConvexPiece> read_convex_pieces(const MeshObjectSource& mesh, const CancelCheck& cancelled) {
  std::vector<ConvexPiece> pieces;
  for (std::size_t i = 0; i < mesh.convex_pieces.size(); ++i) {
    if (cancelled && cancelled()) {
      throw RegistrationCancelled("object: the registration was cancelled (client cancelled or deadline passed)");
    }
    const MeshFileSource& piece = mesh.convex_pieces[i];
    const std::string field = "convex_pieces[" + std::to_string(i) + "]";
    MeshLoadOptions options;
    options.scale = piece.scale;
    try {
      TriangleMesh piece_mesh = read_mesh_bytes(piece.bytes, piece.format, options);
      (void)convex_hull_of_points(piece_mesh.vertices, field);
      pieces.push_back(std::move(piece_mesh.vertices));
    } catch (const InputError& error) {
      throw InputError(field + ": " + error.what());
    }
  }
  return pieces;
}

std::size_t convex_pieces_bytes(const std::vector<ConvexPiece>& pieces) {
  std::size_t bytes = 0;
  for (const ConvexPiece& piece : pieces) bytes += sizeof(ConvexPiece) + piece.capacity() * sizeof(Eigen::Vector3d);
  return bytes;
}

std::string last_path_component(const std::string& filename) {
  const std::size_t slash = filename.find_last_of("/\\");
  return slash == std::string::npos ? filename : filename.substr(slash + 1);
}

// Resolves URDF mesh filenames against the uploaded files: an exact match first, then a unique
// match of the last path component (clients often send "meshes/x.stl" for
// "package://pkg/meshes/x.stl").
MeshResolver make_mesh_resolver(const RobotSource& source) {
  auto files = std::make_shared<std::map<std::string, const std::string*>>();
  for (const auto& [filename, bytes] : source.meshes) (*files)[filename] = &bytes;
  return [files](const std::string& filename) -> std::string {
    if (auto it = files->find(filename); it != files->end()) return *it->second;
    const std::string wanted = last_path_component(filename);
    const std::string* match = nullptr;
    int matches = 0;
    for (const auto& [name, bytes] : *files) {
      if (last_path_component(name) == wanted) {
        match = bytes;
        ++matches;
      }
    }
    if (matches == 1) return *match;
    std::string sent;
    for (const auto& [name, bytes] : *files) sent += (sent.empty() ? "" : ", ") + name;
    throw InputError("meshes: the URDF references '" + filename + "' but " +
                     (matches > 1 ? "several uploaded files end in '" + wanted + "'"
                                  : "no uploaded file matches it") +
                     " (uploaded: " + (sent.empty() ? "none" : sent) + ")");
  };
}

void hash_vector(ContentHasher& hasher, const Eigen::Vector3d& v) {
  hasher.add_double(v.x()).add_double(v.y()).add_double(v.z());
}

template <typename T>
std::size_t vector_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

// What a registration holds while it builds, at least: its upload.
std::size_t upload_bytes(const RobotSource& source) {
  std::size_t bytes = source.urdf.size() + source.hand_spec.size();
  for (const auto& [name, data] : source.meshes) bytes += name.size() + data.size();
  return bytes;
}

std::size_t upload_bytes(const ObjectSource& source) {
  if (const auto* cloud = std::get_if<PointCloudObjectSource>(&source)) {
    return vector_bytes(cloud->cloud.points) + vector_bytes(cloud->cloud.normals) +
           vector_bytes(cloud->cloud.viewpoints) + vector_bytes(cloud->cloud.view_of_point);
  }
  if (const auto* depth = std::get_if<DepthObjectSource>(&source)) {
    std::size_t bytes = 0;
    for (const DepthView& view : depth->views) bytes += sizeof(DepthView) + vector_bytes(view.depth) + vector_bytes(view.mask);
    return bytes;
  }
  const auto* mesh = std::get_if<MeshObjectSource>(&source);
  if (mesh == nullptr) return sizeof(Primitive);
  std::size_t bytes = mesh->bytes.size();
  for (const MeshFileSource& piece : mesh->convex_pieces) bytes += piece.bytes.size();
  return bytes;
}

// Holds a share of the budget while a model builds (registrations in flight count against
// --cache-mb too): first what the parse needs, then, once the counts are known, the estimated
// peak of the build. The finished entry takes the reservation over (hand_over).
template <typename Cache>
class BudgetReservation {
 public:
  BudgetReservation(Cache& cache, const std::function<bool()>& reclaim, std::string what)
      : cache_(cache), reclaim_(reclaim), what_(std::move(what)) {}
  ~BudgetReservation() { cache_.release(bytes_); }
  BudgetReservation(const BudgetReservation&) = delete;
  BudgetReservation& operator=(const BudgetReservation&) = delete;

  /// Holds `bytes` instead of what it held. CacheBudgetError when they exceed the budget
  /// (`stage` says what they are for) or do not fit next to what is in use.
  void hold(std::size_t bytes, const std::string& stage) {
    const std::size_t budget = cache_.budget_bytes();
    if (bytes > budget) {
      throw CacheBudgetError(what_ + ": " + stage + " needs an estimated " + mebibytes(bytes) +
                             ", more than " + budget_text(budget) +
                             "; raise --cache-mb or register a smaller model",
                             /*retryable=*/false);
    }
    cache_.release(std::exchange(bytes_, 0));
    // Frees scenes nobody uses (and with them the models only they held) until it fits.
    while (!cache_.reserve(bytes)) {
      if (!reclaim_ || !reclaim_()) {
        throw CacheBudgetError(what_ + ": " + stage + " needs an estimated " + mebibytes(bytes) +
                               " but models, scenes and registrations in use hold " +
                               mebibytes(cache_.used_bytes()) + " of " + budget_text(budget) +
                               "; retry later");
      }
    }
    bytes_ = bytes;
  }

  std::size_t held() const { return bytes_; }
  std::size_t hand_over() { return std::exchange(bytes_, 0); }

 private:
  Cache& cache_;
  const std::function<bool()>& reclaim_;
  std::string what_;
  std::size_t bytes_ = 0;
};

// A built model must fit the budget by itself: one that does not would be evicted at once and
// every later request would find nothing (NOT_FOUND), so it is refused instead.
void require_fits(std::size_t model_bytes, std::size_t budget, const std::string& what) {
  if (model_bytes > budget) {
    throw CacheBudgetError(what + ": needs an estimated " + mebibytes(model_bytes) +
                           ", more than " + budget_text(budget) +
                           "; raise --cache-mb or register a smaller model",
                           /*retryable=*/false);
  }
}

void check_cancelled(const CancelCheck& cancelled, const std::string& what) {
  if (cancelled && cancelled()) {
    throw RegistrationCancelled(what + ": the registration was cancelled (client cancelled or deadline passed)");
  }
}

// Single flight shares one build among concurrent registrations of the same content. When the
// builder's own client cancels, the others must not inherit that: they try again (one of them
// builds). Their own cancellation still ends them.
template <typename Register>
auto retrying_cancelled_builds(const CancelCheck& cancelled, Register&& attempt) {
  for (;;) {
    try {
      return attempt();
    } catch (const RegistrationCancelled&) {
      if (!cancelled || cancelled()) throw;
    }
  }
}

void hash_options(ContentHasher& hasher, const PointCloudOptions& options) {
  hasher.add_uint(static_cast<std::uint64_t>(options.grid_resolution));
  hasher.add_uint(static_cast<std::uint64_t>(options.neighbours));
  hasher.add_double(options.outlier_std_ratio);
  hasher.add_uint(options.project_to_local_planes ? 1 : 0);
}

// Peak memory of a point-cloud reconstruction and the model it builds, before the triangle
// count is known. Per input point: ~100 bytes (the point, its voxel sample, kd-tree, normal,
// area) plus 12 per neighbour for the neighbour lists, held twice while outliers are removed
// (the new lists are built before the old ones go), and, without viewpoints, 8 + 32 per
// neighbour for the propagation graph and its queue. Per grid vertex 9 (value and flag; the grid
// spans the cloud plus margins, 1.25 * resolution per side at most), and the model of a closed
// surface of ~30 resolution^2 triangles at the ~330 bytes per triangle measured for these meshes
// (tests/bench/object/point_cloud_bench).
std::size_t estimate_point_cloud_build_bytes(std::size_t points, bool has_viewpoints, const PointCloudOptions& options) {
  const auto k = static_cast<std::size_t>(std::max(options.neighbours, 1));
  const std::size_t per_point = 100 + 2 * 12 * k + (has_viewpoints ? 0 : 40 * k);
  const auto side = static_cast<std::size_t>(1.25 * options.grid_resolution + 8);
  const auto triangles = static_cast<std::size_t>(30) * static_cast<std::size_t>(options.grid_resolution) *
                         static_cast<std::size_t>(options.grid_resolution);
  return per_point * points + 9 * side * side * side + 330 * triangles;
}

// Bytes of the cloud back-projected from `views`: a point (24) and its view index (4) per valid
// pixel, at most `max_points` of them.
std::size_t estimate_depth_projection_bytes(const std::vector<DepthView>& views, std::size_t max_points) {
  std::size_t pixels = 0;
  for (const DepthView& view : views) pixels += view.depth.size();
  return 28 * std::min(pixels, max_points);
}

bool model_in_use(const std::variant<CachedRobot, CachedObject>& value) {
  return std::visit([](const auto& entry) { return entry.model.use_count() > 1; }, value);
}

}  // namespace

std::string robot_content_id(const RobotSource& source) {
  std::vector<const std::pair<std::string, std::string>*> meshes;
  for (const auto& mesh : source.meshes) meshes.push_back(&mesh);
  std::sort(meshes.begin(), meshes.end(), [](auto* a, auto* b) { return *a < *b; });
  ContentHasher hasher("frogger.robot.v1");
  hasher.add_bytes(source.urdf).add_bytes(source.hand_spec).add_uint(meshes.size());
  for (const auto* mesh : meshes) hasher.add_bytes(mesh->first).add_bytes(mesh->second);
  return hasher.finish_id();
}

std::string object_content_id(const ObjectSource& source) {
  if (const auto* cloud = std::get_if<PointCloudObjectSource>(&source)) {
    ContentHasher hasher("frogger.object.point_cloud.v1");
    const PointCloud& c = cloud->cloud;
    hasher.add_uint(c.points.size());
    for (const Eigen::Vector3d& p : c.points) hash_vector(hasher, p);
    hasher.add_uint(c.normals.size());
    for (const Eigen::Vector3d& n : c.normals) hash_vector(hasher, n);
    hasher.add_uint(c.viewpoints.size());
    for (const Eigen::Vector3d& v : c.viewpoints) hash_vector(hasher, v);
    hasher.add_uint(c.view_of_point.size());
    for (const std::int32_t v : c.view_of_point) hasher.add_uint(static_cast<std::uint64_t>(v));
    hash_options(hasher, cloud->options);
    return hasher.finish_id();
  }
  if (const auto* depth = std::get_if<DepthObjectSource>(&source)) {
    ContentHasher hasher("frogger.object.depth.v1");
    hasher.add_uint(depth->views.size());
    for (const DepthView& view : depth->views) {
      hasher.add_uint(static_cast<std::uint64_t>(view.width)).add_uint(static_cast<std::uint64_t>(view.height));
      // The float bit patterns (distinct NaN payloads give distinct ids: a duplicate entry at
      // worst, never a wrong one).
      hasher.add_bytes(std::string_view(reinterpret_cast<const char*>(view.depth.data()),
                                        view.depth.size() * sizeof(float)));
      hasher.add_double(view.intrinsics.fx).add_double(view.intrinsics.fy);
      hasher.add_double(view.intrinsics.cx).add_double(view.intrinsics.cy);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) hasher.add_double(view.X_WC.matrix()(r, c));
      }
      hasher.add_bytes(std::string_view(reinterpret_cast<const char*>(view.mask.data()), view.mask.size()));
    }
    hasher.add_uint(depth->crop ? 1 : 0);
    if (depth->crop) {
      hash_vector(hasher, depth->crop->lower);
      hash_vector(hasher, depth->crop->upper);
    }
    hash_options(hasher, depth->options);
    return hasher.finish_id();
  }
  if (const auto* mesh = std::get_if<MeshObjectSource>(&source)) {
    ContentHasher hasher("frogger.object.mesh.v1");
    hasher.add_bytes(mesh->bytes).add_bytes(normalize_format_hint(mesh->format));
    hasher.add_double(mesh->scale);
    // Only when there are pieces, so that the ids of plain meshes stay what they were.
    for (const MeshFileSource& piece : mesh->convex_pieces) {
      hasher.add_bytes("convex_piece").add_bytes(piece.bytes).add_bytes(normalize_format_hint(piece.format));
      hasher.add_double(piece.scale);
    }
    return hasher.finish_id();
  }
  const Primitive& primitive = std::get<Primitive>(source);
  ContentHasher hasher("frogger.object.primitive.v1");
  hasher.add_bytes(to_string(primitive.shape));
  // Only the dimensions the shape uses, so that unused fields cannot change the id.
  switch (primitive.shape) {
    case PrimitiveShape::kSphere: hasher.add_double(primitive.radius); break;
    case PrimitiveShape::kBox: hash_vector(hasher, primitive.size); break;
    case PrimitiveShape::kCylinder:
    case PrimitiveShape::kCapsule:
      hasher.add_double(primitive.radius).add_double(primitive.length);
      break;
    case PrimitiveShape::kEllipsoid: hash_vector(hasher, primitive.semi_axes); break;
  }
  return hasher.finish_id();
}

std::size_t estimate_memory_bytes(const RobotModel& robot) {
  std::size_t bytes = sizeof(RobotModel);
  for (const Link& link : robot.links()) {
    bytes += sizeof(Link) + link.name.capacity() + vector_bytes(link.child_joints) +
             vector_bytes(link.supporting_joints) + vector_bytes(link.collision_shapes);
    for (const CollisionShape& shape : link.collision_shapes) {
      // FCL keeps its own copy of a convex hull, so hulls count twice; 512 bytes covers an FCL
      // primitive's object and bounding data.
      if (shape.hull_vertices) bytes += 2 * vector_bytes(*shape.hull_vertices);
      if (shape.hull_triangles) bytes += 2 * vector_bytes(*shape.hull_triangles);
      bytes += 512 + shape.name.capacity() + shape.mesh_filename.capacity();
    }
  }
  for (const Joint& joint : robot.joints()) bytes += sizeof(Joint) + joint.name.capacity();
  for (const std::string& name : robot.coordinate_names()) bytes += sizeof(name) + name.capacity();
  const auto nq = static_cast<std::size_t>(robot.nq());
  bytes += (4 + robot.couplings().size()) * nq * sizeof(double);
  bytes += robot.collision_pairs().size() * sizeof(std::pair<int, int>);
  return bytes;
}

ModelRegistry::ModelRegistry(std::size_t budget_bytes) : cache_(budget_bytes, model_in_use) {}

Registration<CachedRobot> ModelRegistry::register_robot(const RobotSource& source,
                                                       const CancelCheck& cancelled) {
  const std::string id = robot_content_id(source);
  auto lookup = retrying_cancelled_builds(cancelled, [&] {
    return cache_.get_or_build(robot_key(id), [&] {
      BudgetReservation reservation(cache_, reclaim_, "robot");
      const std::size_t upload = upload_bytes(source);
      reservation.hold(upload, "its upload");
      reservation.hold(std::min(cache_.budget_bytes(), upload + estimate_mesh_parse_bytes(upload)),
                       "its upload and parse");
      check_cancelled(cancelled, "robot");
      RobotModelPtr model = RobotModel::from_strings(source.urdf, source.hand_spec,
                                                     make_mesh_resolver(source), "urdf", "hand_spec");
      check_cancelled(cancelled, "robot");
      CachedRobot entry{id, model, false, estimate_memory_bytes(*model)};
      const std::size_t bytes = entry.memory_bytes;
      require_fits(bytes, cache_.budget_bytes(), "robot");
      // The entry replaces the reservation; room for it is made first when it is larger.
      if (bytes > reservation.held()) reservation.hold(bytes, "the built model");
      return decltype(cache_)::Built{std::move(entry), bytes, reservation.hand_over()};
    });
  });
  return {std::get<CachedRobot>(lookup.value), !lookup.built_now};
}

Registration<CachedObject> ModelRegistry::register_object(const ObjectSource& source,
                                                         const CancelCheck& cancelled) {
  const std::string id = object_content_id(source);
  auto lookup = retrying_cancelled_builds(cancelled, [&] {
    return cache_.get_or_build(object_key(id), [&] {
      BudgetReservation reservation(cache_, reclaim_, "object");
      CachedObject entry;
      entry.id = id;
      if (const auto* mesh = std::get_if<MeshObjectSource>(&source)) {
        // Stage 1: parse (the counts are unknown until then).
        // Capped at the whole budget: only the upload itself must fit.
        const std::size_t upload = upload_bytes(source);
        reservation.hold(upload, "its upload");
        reservation.hold(std::min(cache_.budget_bytes(), upload + estimate_mesh_parse_bytes(upload)),
                         "its upload and parse");
        check_cancelled(cancelled, "object");
        MeshLoadOptions options;
        options.scale = mesh->scale;
        TriangleMesh soup = read_mesh_bytes(mesh->bytes, mesh->format, options);
        check_cancelled(cancelled, "object");
        // Stage 2: refuse a mesh too large to keep, or whose scenes (each builds an FCL BVH of
        // it) could never fit next to it, before the expensive build.
        const std::size_t vertices = soup.vertices.size(), triangles = soup.faces.size();
        const std::size_t model_bytes = estimate_mesh_object_bytes(vertices, triangles);
        require_fits(model_bytes, cache_.budget_bytes(), "object (" + std::to_string(triangles) + " triangles)");
        require_fits(model_bytes + estimate_object_bvh_bytes(vertices, triangles), cache_.budget_bytes(),
                     "object (" + std::to_string(triangles) + " triangles) with the collision BVH of a scene of it");
        reservation.hold(std::min(cache_.budget_bytes(),
                                  upload + estimate_mesh_build_peak_bytes(vertices, triangles)),
                         "its build");
        check_cancelled(cancelled, "object");
        MeshLoadOptions unscaled;  // the soup is in metres already
        entry.model = ObjectModel::from_mesh(std::move(soup), "mesh bytes (" + normalize_format_hint(mesh->format) + ")",
                                             unscaled);
        entry.name = "mesh";
        // Stage 3: the convex pieces.
        check_cancelled(cancelled, "object");
        entry.convex_pieces = std::make_shared<const std::vector<ConvexPiece>>(read_convex_pieces(*mesh, cancelled));
      } else if (std::holds_alternative<PointCloudObjectSource>(source) ||
                 std::holds_alternative<DepthObjectSource>(source)) {
        const std::size_t upload = upload_bytes(source);
        reservation.hold(upload, "its upload");
        check_cancelled(cancelled, "object");
        const auto* given = std::get_if<PointCloudObjectSource>(&source);
        const auto* depth = std::get_if<DepthObjectSource>(&source);
        // Depth images: back-projected first (cheap), then reconstructed like a cloud.
        std::optional<PointCloud> projected;
        if (depth != nullptr) {
          const std::size_t projection =
              upload + estimate_depth_projection_bytes(depth->views, depth->options.max_points);
          require_fits(projection, cache_.budget_bytes(), "depth images (their back-projected points)");
          reservation.hold(projection, "its back-projected points");
          projected = back_project_depth(depth->views, depth->crop, "depth", depth->options.max_points);
        }
        const PointCloud& cloud = given != nullptr ? given->cloud : *projected;
        const PointCloudOptions& options = given != nullptr ? given->options : depth->options;
        // A reconstruction estimated beyond the whole budget is refused before it runs.
        const std::size_t reconstruction =
            upload + estimate_point_cloud_build_bytes(cloud.points.size(), !cloud.viewpoints.empty(), options);
        require_fits(reconstruction, cache_.budget_bytes(),
                     "point-cloud reconstruction (" + std::to_string(cloud.points.size()) + " points)");
        reservation.hold(reconstruction, "its reconstruction");
        check_cancelled(cancelled, "object");
        entry.name = given != nullptr ? "point_cloud" : "depth";
        entry.model = ObjectModel::from_point_cloud(cloud, options, 150.0, entry.name);
      } else {
        reservation.hold(sizeof(Primitive), "its upload");
        const Primitive& primitive = std::get<Primitive>(source);
        entry.model = ObjectModel::from_primitive(primitive);
        entry.name = to_string(primitive.shape);
      }
      entry.memory_bytes = entry.model->memory_bytes() + convex_pieces_bytes(*entry.convex_pieces);
      const std::size_t bytes = entry.memory_bytes;
      require_fits(bytes, cache_.budget_bytes(), "object");
      if (bytes > reservation.held()) reservation.hold(bytes, "the built model");
      return decltype(cache_)::Built{std::move(entry), bytes, reservation.hand_over()};
    });
  });
  return {std::get<CachedObject>(lookup.value), !lookup.built_now};
}

std::optional<CachedRobot> ModelRegistry::find_robot(const std::string& id) {
  auto value = cache_.find(robot_key(id));
  if (!value) return std::nullopt;
  return std::get<CachedRobot>(*value);
}

std::optional<CachedObject> ModelRegistry::find_object(const std::string& id) {
  auto value = cache_.find(object_key(id));
  if (!value) return std::nullopt;
  return std::get<CachedObject>(*value);
}

void ModelRegistry::add_builtin_robot(const std::string& name, RobotModelPtr model) {
  CachedRobot entry{name, std::move(model), true, 0};
  entry.memory_bytes = estimate_memory_bytes(*entry.model);
  const std::size_t bytes = entry.memory_bytes;
  cache_.insert_pinned(robot_key(name), std::move(entry), bytes);
}

void ModelRegistry::add_builtin_object(const std::string& name,
                                       std::shared_ptr<const ObjectModel> model,
                                       std::vector<ConvexPiece> convex_pieces) {
  CachedObject entry{name, std::move(model), name, true, 0};
  entry.convex_pieces = std::make_shared<const std::vector<ConvexPiece>>(std::move(convex_pieces));
  entry.memory_bytes = entry.model->memory_bytes() + convex_pieces_bytes(*entry.convex_pieces);
  const std::size_t bytes = entry.memory_bytes;
  cache_.insert_pinned(object_key(name), std::move(entry), bytes);
}

std::vector<CachedRobot> ModelRegistry::robots() const {
  std::vector<CachedRobot> result;
  for (auto& listing : cache_.snapshot()) {
    if (auto* robot = std::get_if<CachedRobot>(&listing.value)) result.push_back(*robot);
  }
  return result;
}

std::vector<CachedObject> ModelRegistry::objects() const {
  std::vector<CachedObject> result;
  for (auto& listing : cache_.snapshot()) {
    if (auto* object = std::get_if<CachedObject>(&listing.value)) result.push_back(*object);
  }
  return result;
}

}  // namespace frogger::server
