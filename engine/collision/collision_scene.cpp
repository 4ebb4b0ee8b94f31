#include "collision/collision_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "collision/object_geometry.hpp"
#include "collision/self_pair_reach.hpp"
#include "collision/shape_sampling.hpp"
#include "common/error.hpp"

namespace frogger {
namespace {

// Surface sampling of the penetration estimate (see shape_sampling.hpp): 4 mm keeps the
// sagitta of a 3 cm-radius object between samples under 0.1 mm; 6 divisions bound the cost of
// large arm links, which never touch the object in a grasp.
constexpr double kSampleSpacing = 4e-3;
constexpr int kMaxSampleDivisions = 6;
// The exact check's finer sampling of shapes overlapping a mesh object.
constexpr double kExactSampleSpacing = 1e-3;
constexpr int kExactMaxSampleDivisions = 40;

PenetrationSamples group_fine_samples(const CollisionShape& shape, const std::vector<Eigen::Vector3d>& coarse_G) {
  const std::vector<Eigen::Vector3d> fine = sample_shape_surface(shape, kExactSampleSpacing, kExactMaxSampleDivisions);
  std::vector<std::vector<int>> members(coarse_G.size());
  for (std::size_t f = 0; f < fine.size(); ++f) {
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < coarse_G.size(); ++c) {
      const double d2 = (fine[f] - coarse_G[c]).squaredNorm();
      if (d2 < best) {
        best = d2;
        nearest = c;
      }
    }
    members[nearest].push_back(static_cast<int>(f));
  }
  PenetrationSamples out;
  out.group_begin.push_back(0);
  for (std::size_t c = 0; c < coarse_G.size(); ++c) {
    double radius = 0.0;
    for (const int f : members[c]) {
      out.fine_G.push_back(fine[static_cast<std::size_t>(f)]);
      radius = std::max(radius, (fine[static_cast<std::size_t>(f)] - coarse_G[c]).norm());
    }
    out.group_begin.push_back(static_cast<int>(out.fine_G.size()));
    out.group_radius.push_back(radius);
  }
  return out;
}

void validate(const CollisionSettings& s) {
  const auto finite = [](double v) { return std::isfinite(v); };
  require(finite(s.d_min) && s.d_min >= 0.0,
          "collision settings: d_min must be finite and >= 0, got " + std::to_string(s.d_min));
  require(finite(s.d_pen) && s.d_pen >= 0.0,
          "collision settings: d_pen must be finite and >= 0, got " + std::to_string(s.d_pen));
  require(finite(s.cover_detail_distance) && s.cover_detail_distance >= 0.0,
          "collision settings: cover_detail_distance must be finite and >= 0, got " +
              std::to_string(s.cover_detail_distance));
  require(finite(s.activation_distance) && s.activation_distance > s.d_min,
          "collision settings: activation_distance must be finite and > d_min, got " +
              std::to_string(s.activation_distance));
}

}  // namespace

CollisionScene::CollisionScene(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                               const Eigen::Isometry3d& X_WO, const CollisionSettings& settings)
    : robot_(std::move(robot)), object_(std::move(object)), X_WO_(X_WO), settings_(settings) {
  require(robot_ != nullptr, "collision scene: robot model is null");
  validate(settings_);
  require(X_WO_.matrix().allFinite(), "collision scene: object pose X_WO is not finite");
  const Eigen::Matrix3d R = X_WO_.linear();
  require((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
              R.determinant() > 0.0,
          "collision scene: object pose X_WO is not a rigid transform");
  X_OW_ = X_WO_.inverse(Eigen::Isometry);

  // Shapes grouped by link.
  const std::vector<Link>& links = robot_->links();
  link_shape_ranges_.resize(links.size());
  for (size_t l = 0; l < links.size(); ++l) {
    const int first = static_cast<int>(shapes_.size());
    for (const CollisionShape& shape : links[l].collision_shapes) {
      ShapeCollisionData data;
      data.link = static_cast<int>(l);
      data.shape = &shape;
      const fcl::AABBd& box = shape.geometry->aabb_local;
      data.aabb_center_G = 0.5 * (box.min_ + box.max_);
      data.aabb_half_extents_G = 0.5 * (box.max_ - box.min_);
      data.bounding_sphere = bounding_sphere(shape);
      data.surface_samples_G = sample_shape_surface(shape, kSampleSpacing, kMaxSampleDivisions);
      data.support = convex_support(shape);
      shapes_.push_back(std::move(data));
    }
    link_shape_ranges_[l] = {first, static_cast<int>(shapes_.size())};
  }
  const auto has_geometry = [&](int l) {
    const auto [first, last] = link_shape_ranges_[static_cast<size_t>(l)];
    return last > first;
  };

  for (const auto& [a, b] : robot_->collision_pairs()) {
    pairs_.push_back({PairKind::kSelf, a, b, settings_.d_min});
  }

  if (object_) {
    std::set<int> fingertip_links;
    for (const Fingertip& f : robot_->fingertips()) fingertip_links.insert(f.link);
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (!has_geometry(l)) continue;
      const double required = fingertip_links.contains(l) ? -settings_.d_pen : settings_.d_min;
      pairs_.push_back({PairKind::kObject, l, -1, required});
    }
    object_geometry_ = make_object_geometry(*object_);
    object_is_mesh_ = object_->primitive() == nullptr;
    if (!object_is_mesh_) object_support_ = convex_support(*object_->primitive());
    if (object_is_mesh_) {
      for (ShapeCollisionData& data : shapes_) {
        if (data.shape->type == ShapeType::kSphere) continue;  // queried exactly
        data.penetration_samples = group_fine_samples(*data.shape, data.surface_samples_G);
        data.sphere_cover = build_sphere_cover(*data.shape, SphereCoverSettings{});
        max_cover_bulge_ = std::max(max_cover_bulge_, data.sphere_cover.bulge);
      }
    }
    // World AABB of the object's O-frame box; primitives use their exact extents (their
    // tessellation may lie inside the true surface), so the broadphase stays conservative.
    const AxisAlignedBox& box_O = object_->bounding_box();
    Eigen::Vector3d center_O = 0.5 * (box_O.lower + box_O.upper);
    Eigen::Vector3d half_O = 0.5 * (box_O.upper - box_O.lower);
    if (const Primitive* primitive = object_->primitive()) {
      center_O.setZero();
      half_O = primitive_half_extents(*primitive);
    }
    const Eigen::Vector3d center_W = X_WO_ * center_O;
    const Eigen::Vector3d half_W = R.cwiseAbs() * half_O;
    object_aabb_lower_W_ = center_W - half_W;
    object_aabb_upper_W_ = center_W + half_W;
  }

  if (settings_.table) {
    const bool fixed_base = !robot_->has_floating_base();
    const int root_body = links.empty() ? -1 : links.front().rigid_body;
    for (int l = 0; l < static_cast<int>(links.size()); ++l) {
      if (!has_geometry(l)) continue;
      // A fixed base's root body stands on the table.
      if (fixed_base && links[static_cast<size_t>(l)].rigid_body == root_body) continue;
      pairs_.push_back({PairKind::kTable, l, -1, settings_.d_min});
    }
  }

  // Self pairs come first, in RobotModel::collision_pairs() order.
  never_active_.assign(pairs_.size(), 0);
  if (settings_.prune_far_self_pairs) {
    SelfPairReachSettings reach;
    reach.cutoff = settings_.activation_distance;
    const std::vector<bool> far = self_pairs_never_within(*robot_, reach);
    for (size_t k = 0; k < far.size(); ++k) never_active_[k] = far[k] ? 1 : 0;
  }
  for (size_t k = 0; k < pairs_.size(); ++k) {
    if (never_active_[k] == 0) solver_pairs_.push_back(static_cast<int>(k));
  }
}

namespace {
template <typename T>
std::size_t capacity_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::size_t CollisionScene::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + capacity_bytes(pairs_) + capacity_bytes(never_active_) +
                      capacity_bytes(solver_pairs_) + capacity_bytes(shapes_) + capacity_bytes(link_shape_ranges_);
  for (const ShapeCollisionData& shape : shapes_) {
    bytes += capacity_bytes(shape.surface_samples_G) + capacity_bytes(shape.penetration_samples.fine_G) +
             capacity_bytes(shape.penetration_samples.group_begin) +
             capacity_bytes(shape.penetration_samples.group_radius) + capacity_bytes(shape.sphere_cover.nodes);
  }
  if (object_geometry_) bytes += object_geometry_bytes(*object_geometry_);
  return bytes;
}

}  // namespace frogger
