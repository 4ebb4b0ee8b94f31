#include "collision/sphere_cover.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "object/distance_lower_bound.hpp"

namespace frogger {
namespace {

struct LeafSphere {
  Eigen::Vector3d center_G;
  double radius;
};

// Directions on which a leaf's bulge is measured: the 26 lattice directions (where a box cell's
// sphere reaches farthest from the box) and a Fibonacci spiral for curved shapes.
std::vector<Eigen::Vector3d> bulge_directions() {
  std::vector<Eigen::Vector3d> directions;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        if (x != 0 || y != 0 || z != 0) directions.push_back(Eigen::Vector3d(x, y, z).normalized());
      }
    }
  }
  constexpr int kSpiral = 96;
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < kSpiral; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / kSpiral;
    const double planar = std::sqrt(1.0 - z * z);
    directions.emplace_back(planar * std::cos(golden_angle * i), planar * std::sin(golden_angle * i), z);
  }
  return directions;
}

double sphere_bulge(const CollisionShape& shape, const Eigen::Vector3d& center, double radius,
                    const std::vector<Eigen::Vector3d>& directions) {
  double bulge = 0.0;
  for (const Eigen::Vector3d& u : directions) {
    bulge = std::max(bulge, shape_signed_distance(shape, center + radius * u));
  }
  return bulge;
}

// Bounding box of the shape in G.
void shape_bounds(const CollisionShape& shape, Eigen::Vector3d& lower, Eigen::Vector3d& upper) {
  switch (shape.type) {
    case ShapeType::kBox:
      upper = 0.5 * shape.box_size;
      break;
    case ShapeType::kCylinder:
      upper = Eigen::Vector3d(shape.radius, shape.radius, 0.5 * shape.length);
      break;
    case ShapeType::kCapsule:
      upper = Eigen::Vector3d(shape.radius, shape.radius, 0.5 * shape.length + shape.radius);
      break;
    case ShapeType::kSphere:
      upper = Eigen::Vector3d::Constant(shape.radius);
      break;
    case ShapeType::kConvexMesh: {
      lower = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      upper = -lower;
      if (shape.hull_vertices) {
        for (const Eigen::Vector3d& v : *shape.hull_vertices) {
          lower = lower.cwiseMin(v);
          upper = upper.cwiseMax(v);
        }
      }
      if (!(lower.array() <= upper.array()).all()) lower = upper = Eigen::Vector3d::Zero();
      return;
    }
  }
  lower = -upper;
}

// Adaptive octree over the shape's box: cells that miss the surface are dropped (their sphere
// lies wholly outside or inside), cells whose circumscribed sphere bulges too far are split.
void subdivide(const CollisionShape& shape, const SphereCoverSettings& settings,
               const std::vector<Eigen::Vector3d>& directions, const Eigen::Vector3d& center,
               const Eigen::Vector3d& half, std::vector<LeafSphere>& leaves, double& bulge) {
  const double radius = half.norm();
  const double sd = shape_signed_distance(shape, center);
  // A surface point x in the cell has |sd(c)| ≤ |x − c| ≤ radius, so these cells hold none.
  if (sd > radius || sd < -radius) return;
  const double cell_bulge = sphere_bulge(shape, center, radius, directions);
  if (cell_bulge <= settings.max_bulge || half.maxCoeff() <= settings.min_cell_half_size) {
    leaves.push_back({center, radius});
    bulge = std::max(bulge, cell_bulge);
    return;
  }
  for (int octant = 0; octant < 8; ++octant) {
    const Eigen::Vector3d sign((octant & 1) ? 1.0 : -1.0, (octant & 2) ? 1.0 : -1.0,
                               (octant & 4) ? 1.0 : -1.0);
    subdivide(shape, settings, directions, center + 0.5 * sign.cwiseProduct(half), 0.5 * half,
              leaves, bulge);
  }
}

// Capsules are exactly swept spheres: spheres on the segment, enlarged to close the gaps.
void cover_capsule(const CollisionShape& shape, double max_bulge, std::vector<LeafSphere>& leaves,
                   double& bulge) {
  const double r = shape.radius;
  const double half_gap_limit = std::sqrt((r + max_bulge) * (r + max_bulge) - r * r);
  const int intervals =
      shape.length > 0.0 ? std::max(1, static_cast<int>(std::ceil(shape.length / (2.0 * half_gap_limit)))) : 0;
  const double half_gap = intervals > 0 ? 0.5 * shape.length / intervals : 0.0;
  const double radius = std::sqrt(r * r + half_gap * half_gap);
  for (int i = 0; i <= intervals; ++i) {
    const double z = intervals > 0 ? -0.5 * shape.length + shape.length * i / intervals : 0.0;
    leaves.push_back({Eigen::Vector3d(0.0, 0.0, z), radius});
  }
  bulge = radius - r;
}

// Median split along the longest axis of the leaf centres; nodes in depth-first order.
int build_tree(std::vector<LeafSphere>& leaves, int first, int last, int depth,
               std::vector<SphereCoverNode>& nodes) {
  require(depth < SphereCover::kMaxDepth, "sphere cover: tree too deep");
  Eigen::Vector3d lower = leaves[static_cast<size_t>(first)].center_G, upper = lower;
  for (int i = first; i < last; ++i) {
    lower = lower.cwiseMin(leaves[static_cast<size_t>(i)].center_G);
    upper = upper.cwiseMax(leaves[static_cast<size_t>(i)].center_G);
  }
  SphereCoverNode node;
  node.center_G = 0.5 * (lower + upper);
  for (int i = first; i < last; ++i) {
    const LeafSphere& leaf = leaves[static_cast<size_t>(i)];
    node.radius = std::max(node.radius, (leaf.center_G - node.center_G).norm() + leaf.radius);
  }
  const int index = static_cast<int>(nodes.size());
  nodes.push_back(node);
  if (last - first == 1) {
    nodes.back().center_G = leaves[static_cast<size_t>(first)].center_G;
    nodes.back().radius = leaves[static_cast<size_t>(first)].radius;
    return depth;
  }
  int axis = 0;
  (upper - lower).maxCoeff(&axis);
  const int middle = first + (last - first) / 2;
  std::nth_element(leaves.begin() + first, leaves.begin() + middle, leaves.begin() + last,
                   [axis](const LeafSphere& a, const LeafSphere& b) {
                     return a.center_G[axis] < b.center_G[axis];
                   });
  const int left_depth = build_tree(leaves, first, middle, depth + 1, nodes);
  nodes[static_cast<size_t>(index)].second_child = static_cast<std::int32_t>(nodes.size());
  const int right_depth = build_tree(leaves, middle, last, depth + 1, nodes);
  return std::max(left_depth, right_depth);
}

}  // namespace

double shape_signed_distance(const CollisionShape& shape, const Eigen::Vector3d& p) {
  switch (shape.type) {
    case ShapeType::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * shape.box_size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector2d d(p.head<2>().norm() - shape.radius, std::abs(p.z()) - 0.5 * shape.length);
      return std::min(d.maxCoeff(), 0.0) + d.cwiseMax(0.0).norm();
    }
    case ShapeType::kCapsule: {
      const double z = std::clamp(p.z(), -0.5 * shape.length, 0.5 * shape.length);
      return (p - Eigen::Vector3d(0.0, 0.0, z)).norm() - shape.radius;
    }
    case ShapeType::kSphere:
      return p.norm() - shape.radius;
    case ShapeType::kConvexMesh: {
      double sd = -std::numeric_limits<double>::infinity();
      if (shape.hull_vertices && shape.hull_triangles) {
        const std::vector<Eigen::Vector3d>& v = *shape.hull_vertices;
        for (const Eigen::Vector3i& t : *shape.hull_triangles) {
          const Eigen::Vector3d& a = v[static_cast<size_t>(t[0])];
          const Eigen::Vector3d normal =
              (v[static_cast<size_t>(t[1])] - a).cross(v[static_cast<size_t>(t[2])] - a);
          const double norm = normal.norm();
          if (norm > 0.0) sd = std::max(sd, normal.dot(p - a) / norm);
        }
      }
      return std::isfinite(sd) ? sd : p.norm();
    }
  }
  return p.norm();
}

SphereCover build_sphere_cover(const CollisionShape& shape, const SphereCoverSettings& settings) {
  require(settings.max_bulge > 0.0 && settings.initial_cell_half_size > 0.0 &&
              settings.min_cell_half_size > 0.0,
          "sphere cover: settings must be positive");
  std::vector<LeafSphere> leaves;
  double bulge = 0.0;
  switch (shape.type) {
    case ShapeType::kSphere:
      leaves.push_back({Eigen::Vector3d::Zero(), shape.radius});
      break;
    case ShapeType::kCapsule:
      cover_capsule(shape, settings.max_bulge, leaves, bulge);
      break;
    case ShapeType::kBox:
    case ShapeType::kCylinder:
    case ShapeType::kConvexMesh: {
      Eigen::Vector3d lower, upper;
      shape_bounds(shape, lower, upper);
      const Eigen::Vector3d size = upper - lower;
      Eigen::Vector3i cells;
      for (int i = 0; i < 3; ++i) {
        cells[i] = std::max(1, static_cast<int>(std::ceil(size[i] / (2.0 * settings.initial_cell_half_size))));
      }
      const Eigen::Vector3d half = 0.5 * size.cwiseQuotient(cells.cast<double>());
      const std::vector<Eigen::Vector3d> directions = bulge_directions();
      for (int i = 0; i < cells.x(); ++i) {
        for (int j = 0; j < cells.y(); ++j) {
          for (int k = 0; k < cells.z(); ++k) {
            const Eigen::Vector3d center =
                lower + Eigen::Vector3d(2 * i + 1, 2 * j + 1, 2 * k + 1).cwiseProduct(half);
            subdivide(shape, settings, directions, center, half, leaves, bulge);
          }
        }
      }
      break;
    }
  }
  SphereCover cover;
  cover.num_leaves = static_cast<int>(leaves.size());
  cover.bulge = bulge;
  if (!leaves.empty()) {
    cover.nodes.reserve(2 * leaves.size());
    build_tree(leaves, 0, static_cast<int>(leaves.size()), 0, cover.nodes);
  }
  return cover;
}

SphereCoverHit query_sphere_cover(const SphereCover& cover, const Eigen::Isometry3d& X_OG,
                                  const ObjectModel& object, double cutoff, double coarse_above) {
  SphereCoverHit hit;
  if (cover.nodes.empty()) return hit;
  struct Pending {
    int node;
    double parent_value;  // s at the parent's centre (unused for the root)
    Eigen::Vector3d parent_center_O;
  };
  // Depth-first: each pop pushes at most two, so depth + 1 slots suffice.
  std::array<Pending, SphereCover::kMaxDepth + 2> stack;
  int top = 0;
  stack[static_cast<size_t>(top++)] = {0, 0.0, Eigen::Vector3d::Zero()};
  const SdfQueryOptions options{HessianMethod::kNone, nullptr};
  SdfResult sdf;
  while (top > 0) {
    const Pending pending = stack[static_cast<size_t>(--top)];
    const SphereCoverNode& node = cover.nodes[static_cast<size_t>(pending.node)];
    const Eigen::Vector3d center_O = X_OG * node.center_G;
    // Lipschitz bound from the parent's value, free of a query (none for the root).
    if (pending.node != 0 &&
        pending.parent_value - (center_O - pending.parent_center_O).norm() - node.radius >= cutoff) {
      continue;
    }
    ++hit.sdf_queries;
    // Proven s(c) >= cutoff + r (with a margin far above the rounding of the test below): the
    // full query would skip this node too, so skipping it here changes nothing.
    if (cutoff < std::numeric_limits<double>::infinity() &&
        distance_proven_at_least(object, center_O,
                                 cutoff + node.radius + 1e-12 * (std::abs(cutoff) + node.radius))) {
      continue;
    }
    object.query(center_O, options, sdf);
    const double bound = sdf.distance - node.radius;
    if (bound >= cutoff) continue;
    if (node.is_leaf() || bound >= coarse_above) {
      cutoff = bound;
      hit.phi = bound;
      hit.center_O = center_O;
      hit.radius = node.radius;
      hit.sdf = sdf;
      hit.leaf = pending.node;
      continue;
    }
    // The child that the SDF's linearization puts nearer is popped first: it tightens the
    // cutoff sooner.
    const int first = pending.node + 1;
    const int second = node.second_child;
    const auto estimate = [&](int child) {
      const SphereCoverNode& c = cover.nodes[static_cast<size_t>(child)];
      return sdf.gradient.dot(X_OG.linear() * (c.center_G - node.center_G)) - c.radius;
    };
    const bool first_nearer = estimate(first) <= estimate(second);
    stack[static_cast<size_t>(top++)] = {first_nearer ? second : first, sdf.distance, center_O};
    stack[static_cast<size_t>(top++)] = {first_nearer ? first : second, sdf.distance, center_O};
  }
  return hit;
}

}  // namespace frogger
