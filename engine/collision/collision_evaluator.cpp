#include "collision/collision_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "collision/bounding_sphere.hpp"
#include "collision/gjk_distance.hpp"
#include "collision/lowest_point.hpp"
#include "collision/sphere_cover.hpp"
#include "common/error.hpp"
#include "robot/kinematics.hpp"

namespace frogger {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Below this separation of the witness points the normal is taken from the pair's history.
constexpr double kDegenerateSeparation = 1e-9;
// Exact check: shapes at least this far from a mesh object by the SDF bound report the bound.
constexpr double kExactCheckFarDistance = 0.01;
// Exact check: value reported for geometries that intersect with no measurable depth.
constexpr double kTouchingOverlap = -1e-12;

// Lower bound on the distance between two axis-aligned boxes (0 when they overlap).
double aabb_distance(const Eigen::Vector3d& lo1, const Eigen::Vector3d& hi1,
                     const Eigen::Vector3d& lo2, const Eigen::Vector3d& hi2) {
  const Eigen::Vector3d gap = (lo2 - hi1).cwiseMax(lo1 - hi2).cwiseMax(0.0);
  return gap.norm();
}

// A shape pair is skipped when its lower bound is at least the threshold plus this (m): the
// bound and the exact query round differently, so a bound equal to the pair's best value could
// hide a candidate a rounding error below it.
constexpr double kPruneMargin = 1e-9;

// What a shape pair's distance lower bound must reach for the pair to be skipped: the
// activation distance, or just above the pair's best φ so far when that is positive. Never
// ≤ 0: the AABB and sphere-to-box gaps bound the distance of separated shapes only (they are
// 0 or meaningless once the shapes overlap), and a penetration depth from FCL is an estimate.
double prune_threshold(double best_phi, double activation) {
  return best_phi > 0.0 ? std::min(best_phi + kPruneMargin, activation) : activation;
}

// Witness points from FCL with a = nearest point on A, b on B: φ = n̂ᵀ(a − b), so n̂ points from
// b to a when apart and is flipped when overlapping (then a is A's deepest point inside B).
void set_normal_from_witnesses(ShapeDistance& d) {
  const Eigen::Vector3d diff = d.p_WA - d.p_WB;
  const double separation = diff.norm();
  if (separation > kDegenerateSeparation) {
    d.normal_W = (d.phi < 0.0 ? -1.0 : 1.0) * diff / separation;
    d.normal_defined = true;
  }
}

void keep_minimum(ShapeDistance& best, const ShapeDistance& candidate) {
  if (candidate.phi < best.phi) best = candidate;
}

fcl::Transform3d to_fcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = X.linear();
  t.translation() = X.translation();
  return t;
}

}  // namespace

CollisionEvaluator::CollisionEvaluator(std::shared_ptr<const CollisionScene> scene)
    : scene_(std::move(scene)) {
  require(scene_ != nullptr, "collision evaluator: scene is null");
  const int n = scene_->num_constraints();
  const int nq = scene_->robot().nq();
  witnesses_.resize(static_cast<size_t>(n));
  // Before any history, the world z axis is as good a guess as any for a degenerate pair.
  last_normal_W_.assign(static_cast<size_t>(n), Eigen::Vector3d::UnitZ());
  const size_t num_shapes = scene_->shapes().size();
  X_WG_.resize(num_shapes, Eigen::Isometry3d::Identity());
  aabb_lower_W_.resize(num_shapes, Eigen::Vector3d::Zero());
  aabb_upper_W_.resize(num_shapes, Eigen::Vector3d::Zero());
  sphere_center_W_.resize(num_shapes, Eigen::Vector3d::Zero());
  J_a_.setZero(3, nq);
  J_b_.setZero(3, nq);
  distance_request_ = fcl::DistanceRequestd(true, false, 0.0, 0.0, 1e-8, fcl::GST_INDEP);
  collision_request_ = fcl::CollisionRequestd(1, true);
  collision_result_.clear();
}

void CollisionEvaluator::update_shape_poses(const KinematicsData& kin) {
  const std::vector<ShapeCollisionData>& shapes = scene_->shapes();
  // Checked without building the message up front: evaluate() must not allocate.
  if (kin.R_WL.size() != scene_->robot().links().size()) {
    throw InputError("collision evaluator: kinematics data belongs to another robot");
  }
  for (size_t s = 0; s < shapes.size(); ++s) {
    const ShapeCollisionData& data = shapes[s];
    const size_t l = static_cast<size_t>(data.link);
    Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
    X_WL.linear() = kin.R_WL[l];
    X_WL.translation() = kin.p_WL[l];
    X_WG_[s] = X_WL * data.shape->X_LG;
    const Eigen::Vector3d center_W = X_WG_[s] * data.aabb_center_G;
    const Eigen::Vector3d half_W = X_WG_[s].linear().cwiseAbs() * data.aabb_half_extents_G;
    aabb_lower_W_[s] = center_W - half_W;
    aabb_upper_W_[s] = center_W + half_W;
    sphere_center_W_[s] = X_WG_[s] * data.bounding_sphere.center_G;
  }
}

// Convex shape vs convex shape (robot–robot or robot–primitive object). Apart: FCL's GJK
// distance, exact. Overlapping: FCL collide() with one contact (dedicated box–box, sphere–box,
// capsule routines, libccd MPR otherwise) gives the depth, normal and contact point. FCL 0.7's
// EPA signed distance is not used: it aborts on an internal assertion for some overlapping
// configurations of the Allegro links (seen in test_collision_hand).
double CollisionEvaluator::convex_distance(const ConvexSupport& support_a,
                                           const fcl::CollisionGeometryd* geometry_a,
                                           const Eigen::Isometry3d& X_WA, const ConvexSupport& support_b,
                                           const fcl::CollisionGeometryd* geometry_b,
                                           const Eigen::Isometry3d& X_WB, Eigen::Vector3d& p_WA,
                                           Eigen::Vector3d& p_WB) {
  const GjkDistance gjk = gjk_distance(support_a, X_WA, support_b, X_WB);
  if (gjk.separated_cores) {
    p_WA = gjk.p_WA;
    p_WB = gjk.p_WB;
    return gjk.distance;
  }
  return fcl_convex_distance(geometry_a, X_WA, geometry_b, X_WB, p_WA, p_WB);
}

double CollisionEvaluator::checked_convex_distance(const ShapeCollisionData& a, const Eigen::Isometry3d& X_WA,
                                                   const ConvexSupport& support_b,
                                                   const fcl::CollisionGeometryd* geometry_b,
                                                   const Eigen::Isometry3d& X_WB) {
  Eigen::Vector3d p_WA, p_WB;
  double value = kInfinity;
  // FCL 0.7's libccd GJK returns box–box distances centimetres too large in some Allegro
  // finger configurations, its own GJK is ~1e-4 m loose on cylinders (both found against our
  // GJK and a brute-force sampling of the surfaces, test_collision_hand).
  for (const fcl::GJKSolverType solver : {fcl::GST_LIBCCD, fcl::GST_INDEP}) {
    distance_request_.gjk_solver_type = solver;
    value = std::min(value, fcl_convex_distance(a.shape->geometry.get(), X_WA, geometry_b, X_WB, p_WA, p_WB));
  }
  distance_request_.gjk_solver_type = fcl::GST_INDEP;
  const GjkDistance gjk = gjk_distance(a.support, X_WA, support_b, X_WB);
  if (gjk.separated_cores) value = std::min(value, gjk.distance);
  return value;
}

double CollisionEvaluator::fcl_convex_distance(const fcl::CollisionGeometryd* geometry_a,
                                               const Eigen::Isometry3d& X_WA,
                                               const fcl::CollisionGeometryd* geometry_b,
                                               const Eigen::Isometry3d& X_WB, Eigen::Vector3d& p_WA,
                                               Eigen::Vector3d& p_WB) {
  const fcl::Transform3d tf_a = to_fcl(X_WA), tf_b = to_fcl(X_WB);
  distance_request_.enable_signed_distance = false;
  distance_result_.clear();
  fcl::distance(geometry_a, tf_a, geometry_b, tf_b, distance_request_, distance_result_);
  if (distance_result_.min_distance > 0.0) {
    // Checked by test: for two native shapes FCL 0.7 returns both points in the world frame,
    // the first on the first geometry.
    p_WA = distance_result_.nearest_points[0];
    p_WB = distance_result_.nearest_points[1];
    return distance_result_.min_distance;
  }
  collision_result_.clear();
  fcl::collide(geometry_a, tf_a, geometry_b, tf_b, collision_request_, collision_result_);
  if (collision_result_.numContacts() == 0) {
    // Touching within GJK's tolerance but not intersecting.
    p_WA = distance_result_.nearest_points[0];
    p_WB = distance_result_.nearest_points[1];
    return 0.0;
  }
  const fcl::Contactd& contact = collision_result_.getContact(0);
  // FCL's contact normal points from the first geometry to the second (checked by test): the
  // deepest points are half the depth either side of the reported contact point.
  const double depth = std::max(contact.penetration_depth, 0.0);
  p_WA = contact.pos + 0.5 * depth * contact.normal;
  p_WB = contact.pos - 0.5 * depth * contact.normal;
  return -depth;
}

void CollisionEvaluator::sphere_object_distance(int shape, ShapeDistance& out) const {
  const CollisionScene& scene = *scene_;
  const double radius = scene.shapes()[static_cast<size_t>(shape)].shape->radius;
  const Eigen::Vector3d p_WC = X_WG_[static_cast<size_t>(shape)].translation();
  SdfResult sdf;
  scene.object()->query(scene.X_OW() * p_WC, SdfQueryOptions{HessianMethod::kNone, nullptr}, sdf);
  out.phi = sdf.distance - radius;
  out.normal_W = scene.X_WO().linear() * sdf.gradient;
  out.normal_defined = true;
  out.p_WA = p_WC - radius * out.normal_W;
  out.p_WB = scene.X_WO() * sdf.closest_point;
  out.shape_a = shape;
}

void CollisionEvaluator::sampled_penetration(int shape, ShapeDistance& out) const {
  const CollisionScene& scene = *scene_;
  const ObjectModel& object = *scene.object();
  const ShapeCollisionData& data = scene.shapes()[static_cast<size_t>(shape)];
  const PenetrationSamples& fine = data.penetration_samples;
  const Eigen::Isometry3d X_OG = scene.X_OW() * X_WG_[static_cast<size_t>(shape)];
  // Coarse samples first, then only the groups of fine samples that could hold a deeper point
  // (s(fine) ≥ s(coarse) − radius): the same minimum as querying every fine sample.
  const std::size_t num_coarse = data.surface_samples_G.size();
  std::vector<std::pair<double, std::size_t>> coarse(num_coarse);
  double deepest = kInfinity;
  Eigen::Vector3d p_O_deepest = X_OG.translation();
  for (std::size_t c = 0; c < num_coarse; ++c) {
    const Eigen::Vector3d p_O = X_OG * data.surface_samples_G[c];
    coarse[c] = {object.signed_distance(p_O), c};
    if (coarse[c].first < deepest) {
      deepest = coarse[c].first;
      p_O_deepest = p_O;
    }
  }
  std::sort(coarse.begin(), coarse.end());
  for (const auto& [value, c] : coarse) {
    if (value - fine.group_radius[c] >= deepest) break;  // sorted: no later group can do better
    for (int f = fine.group_begin[c]; f < fine.group_begin[c + 1]; ++f) {
      const Eigen::Vector3d p_O = X_OG * fine.fine_G[static_cast<size_t>(f)];
      const double s = object.signed_distance(p_O);
      if (s < deepest) {
        deepest = s;
        p_O_deepest = p_O;
      }
    }
  }
  SdfResult sdf;
  object.query(p_O_deepest, SdfQueryOptions{HessianMethod::kNone, nullptr}, sdf);
  // The shape overlaps, so its value is at most zero even when every sample lies outside.
  out.phi = std::min(sdf.distance, 0.0);
  out.normal_W = scene.X_WO().linear() * sdf.gradient;
  out.normal_defined = true;
  out.p_WA = scene.X_WO() * p_O_deepest;
  out.p_WB = out.p_WA - sdf.distance * out.normal_W;
  out.shape_a = shape;
}

void CollisionEvaluator::cover_object_distance(int shape, double cutoff, ShapeDistance& out) {
  const CollisionScene& scene = *scene_;
  const ShapeCollisionData& data = scene.shapes()[static_cast<size_t>(shape)];
  out.shape_a = shape;
  const Eigen::Isometry3d X_OG = scene.X_OW() * X_WG_[static_cast<size_t>(shape)];
  const double detail = scene.settings().cover_detail_distance;
  const SphereCoverHit hit = query_sphere_cover(data.sphere_cover, X_OG, *scene.object(), cutoff,
                                                detail > 0.0 ? detail : kInfinity);
  sdf_queries_ += hit.sdf_queries;
  if (hit.leaf < 0) return;  // nothing below the cutoff: φ stays +∞
  // The deciding leaf sphere acts as the shape: φ = s(c) − r, ∇φ = ∇s(c)ᵀ J_c (a point on the
  // sphere along the normal has the same projected Jacobian).
  out.phi = hit.phi;
  out.normal_W = scene.X_WO().linear() * hit.sdf.gradient;
  out.normal_defined = true;
  out.p_WA = scene.X_WO() * hit.center_O - hit.radius * out.normal_W;
  out.p_WB = scene.X_WO() * hit.sdf.closest_point;
}

void CollisionEvaluator::shape_object_distance(int shape, double cutoff, ShapeDistance& out) {
  const CollisionScene& scene = *scene_;
  const ShapeCollisionData& data = scene.shapes()[static_cast<size_t>(shape)];
  out.shape_a = shape;
  if (data.shape->type == ShapeType::kSphere) {
    sphere_object_distance(shape, out);
    return;
  }
  if (scene.object_is_mesh()) {
    cover_object_distance(shape, cutoff, out);
    return;
  }
  const Eigen::Isometry3d& X_WG = X_WG_[static_cast<size_t>(shape)];
  out.phi = convex_distance(data.support, data.shape->geometry.get(), X_WG, scene.object_support(),
                            scene.object_geometry().get(), scene.X_WO(), out.p_WA, out.p_WB);
  set_normal_from_witnesses(out);
}

void CollisionEvaluator::table_distance(int shape, ShapeDistance& out) const {
  const ShapeCollisionData& data = scene_->shapes()[static_cast<size_t>(shape)];
  out.p_WA = lowest_point_W(*data.shape, X_WG_[static_cast<size_t>(shape)]);
  out.phi = out.p_WA.z();
  out.p_WB = Eigen::Vector3d(out.p_WA.x(), out.p_WA.y(), 0.0);
  out.normal_W = Eigen::Vector3d::UnitZ();
  out.normal_defined = true;
  out.shape_a = shape;
}

void CollisionEvaluator::evaluate(const KinematicsData& kin, Eigen::Ref<Eigen::VectorXd> g,
                                  Eigen::MatrixXd* dg_dq) {
  const CollisionScene& scene = *scene_;
  const RobotModel& robot = scene.robot();
  const int n = scene.num_constraints();
  if (g.size() != n) {
    throw InputError("collision evaluator: g has " + std::to_string(g.size()) +
                     " entries, expected " + std::to_string(n));
  }
  if (dg_dq != nullptr) {
    if (dg_dq->rows() != n || dg_dq->cols() != robot.nq()) dg_dq->resize(n, robot.nq());
    dg_dq->setZero();
  }
  update_shape_poses(kin);
  sdf_queries_ = 0;
  narrowphase_queries_ = 0;
  const double activation = scene.settings().activation_distance;

  for (int k = 0; k < n; ++k) {
    const CollisionPair& pair = scene.pairs()[static_cast<size_t>(k)];
    if (scene.never_active(k)) {
      // Proven to stay at least the activation distance apart: the inactive constant.
      PairWitness& witness = witnesses_[static_cast<size_t>(k)];
      witness = PairWitness{};
      witness.distance = activation;
      g[k] = activation - pair.required_distance;
      continue;
    }
    const auto [first_a, last_a] = scene.link_shape_range(pair.link_a);
    ShapeDistance best;
    // Object pairs take their spheres first: exact and cheap, they set the cutoff below which
    // the link's other shapes must go to matter.
    const int passes = pair.kind == PairKind::kObject ? 2 : 1;
    for (int pass = 0; pass < passes; ++pass) {
      for (int sa = first_a; sa < last_a; ++sa) {
        const size_t ua = static_cast<size_t>(sa);
        if (passes == 2 &&
            (scene.shapes()[ua].shape->type == ShapeType::kSphere) != (pass == 0)) {
          continue;
        }
        switch (pair.kind) {
          case PairKind::kSelf: {
            const auto [first_b, last_b] = scene.link_shape_range(pair.link_b);
            for (int sb = first_b; sb < last_b; ++sb) {
              const size_t ub = static_cast<size_t>(sb);
              // Skipped when neither the row nor the pair's minimum could take its value.
              const double threshold = prune_threshold(best.phi, activation);
              if (aabb_distance(aabb_lower_W_[ua], aabb_upper_W_[ua], aabb_lower_W_[ub],
                                aabb_upper_W_[ub]) >= threshold ||
                  sphere_sphere_lower_bound(sphere_center_W_[ua], scene.shapes()[ua].bounding_sphere.radius,
                                            sphere_center_W_[ub],
                                            scene.shapes()[ub].bounding_sphere.radius) >= threshold) {
                continue;
              }
              ++narrowphase_queries_;
              ShapeDistance d;
              d.phi = convex_distance(scene.shapes()[ua].support, scene.shapes()[ua].shape->geometry.get(),
                                      X_WG_[ua], scene.shapes()[ub].support,
                                      scene.shapes()[ub].shape->geometry.get(), X_WG_[ub], d.p_WA, d.p_WB);
              d.shape_a = sa;
              d.shape_b = sb;
              set_normal_from_witnesses(d);
              keep_minimum(best, d);
            }
            break;
          }
          case PairKind::kObject: {
            // A mesh object's sphere cover may report less than the true distance, so a bound
            // on the latter cannot stand in for it below the activation distance: those shapes
            // keep the AABB cut at the activation distance alone.
            const bool cover = scene.object_is_mesh() && scene.shapes()[ua].shape->type != ShapeType::kSphere;
            const double threshold = cover ? activation : prune_threshold(best.phi, activation);
            if (aabb_distance(aabb_lower_W_[ua], aabb_upper_W_[ua], scene.object_aabb_lower_W(),
                              scene.object_aabb_upper_W()) >= threshold ||
                (!cover && point_box_distance(sphere_center_W_[ua], scene.object_aabb_lower_W(),
                                   scene.object_aabb_upper_W()) -
                        scene.shapes()[ua].bounding_sphere.radius >=
                    threshold)) {
              continue;
            }
            ++narrowphase_queries_;
            ShapeDistance d;
            // Shapes that cannot beat the pair's current minimum (or the cut-off) are skipped.
            shape_object_distance(sa, std::min(best.phi, activation), d);
            keep_minimum(best, d);
            break;
          }
          case PairKind::kTable: {
            if (aabb_lower_W_[ua].z() >= activation) continue;
            ++narrowphase_queries_;
            ShapeDistance d;
            table_distance(sa, d);
            keep_minimum(best, d);
            break;
          }
        }
      }
    }

    PairWitness& witness = witnesses_[static_cast<size_t>(k)];
    witness.active = best.phi < activation;
    if (!witness.active) {
      // Culled or far: the constant value min(φ, activation) − d is exact.
      witness.distance = activation;
      witness.shape_a = best.shape_a;
      witness.shape_b = best.shape_b;
      g[k] = activation - pair.required_distance;
      continue;
    }
    if (best.normal_defined) {
      last_normal_W_[static_cast<size_t>(k)] = best.normal_W;
    } else {
      best.normal_W = last_normal_W_[static_cast<size_t>(k)];
    }
    witness.distance = best.phi;
    witness.p_WA = best.p_WA;
    witness.p_WB = best.p_WB;
    witness.normal_W = best.normal_W;
    witness.shape_a = best.shape_a;
    witness.shape_b = best.shape_b;
    g[k] = best.phi - pair.required_distance;

    if (dg_dq == nullptr) continue;
    // ∇φ = n̂ᵀ (J_a − J_b), witness points fixed on their links.
    const Eigen::Isometry3d X_WLa = kin.X_WL(pair.link_a);
    point_jacobian(robot, kin, pair.link_a, X_WLa.inverse(Eigen::Isometry) * best.p_WA, J_a_);
    if (pair.kind == PairKind::kSelf) {
      const Eigen::Isometry3d X_WLb = kin.X_WL(pair.link_b);
      point_jacobian(robot, kin, pair.link_b, X_WLb.inverse(Eigen::Isometry) * best.p_WB, J_b_);
      dg_dq->row(k).noalias() = best.normal_W.transpose() * (J_a_ - J_b_);
    } else {
      dg_dq->row(k).noalias() = best.normal_W.transpose() * J_a_;
    }
  }
}

void CollisionEvaluator::exact_signed_distances(const KinematicsData& kin,
                                                Eigen::Ref<Eigen::VectorXd> phi) {
  const CollisionScene& scene = *scene_;
  const int n = scene.num_constraints();
  require(phi.size() == n, "collision evaluator: phi has " + std::to_string(phi.size()) +
                               " entries, expected " + std::to_string(n));
  update_shape_poses(kin);
  for (int k = 0; k < n; ++k) {
    const CollisionPair& pair = scene.pairs()[static_cast<size_t>(k)];
    const auto [first_a, last_a] = scene.link_shape_range(pair.link_a);
    double value = kInfinity;
    for (int sa = first_a; sa < last_a; ++sa) {
      const size_t ua = static_cast<size_t>(sa);
      const ShapeCollisionData& data = scene.shapes()[ua];
      ShapeDistance d;
      switch (pair.kind) {
        case PairKind::kSelf: {
          const auto [first_b, last_b] = scene.link_shape_range(pair.link_b);
          for (int sb = first_b; sb < last_b; ++sb) {
            const size_t ub = static_cast<size_t>(sb);
            value = std::min(value, checked_convex_distance(data, X_WG_[ua], scene.shapes()[ub].support,
                                                            scene.shapes()[ub].shape->geometry.get(),
                                                            X_WG_[ub]));
          }
          break;
        }
        case PairKind::kTable:
          table_distance(sa, d);
          value = std::min(value, d.phi);
          break;
        case PairKind::kObject: {
          if (data.shape->type == ShapeType::kSphere) {
            sphere_object_distance(sa, d);
            value = std::min(value, d.phi);
            break;
          }
          if (!scene.object_is_mesh()) {
            value = std::min(value, checked_convex_distance(data, X_WG_[ua], scene.object_support(),
                                                            scene.object_geometry().get(), scene.X_WO()));
            break;
          }
          // Mesh object. The SDF is 1-Lipschitz: no point of the shape is closer to the surface
          // than s(c) − r (c, r: the shape's bounding sphere). Pairs that far cannot violate
          // any clearance, and FCL's BVH distance is most of the check's time: report the bound.
          const Eigen::Vector3d center_W = X_WG_[ua] * data.aabb_center_G;
          const double bound = scene.object()->signed_distance(scene.X_OW() * center_W) -
                               data.aabb_half_extents_G.norm();
          if (bound >= kExactCheckFarDistance) {
            value = std::min(value, bound);
            break;
          }
          // Closer: collide() on the full mesh decides overlap; apart, the BVH distance is exact
          // (with the inside test for a shape that touches no triangle).
          fcl::CollisionRequestd request(1000, true);
          fcl::CollisionResultd result;
          fcl::collide(scene.object_geometry().get(), to_fcl(scene.X_WO()),
                       data.shape->geometry.get(), to_fcl(X_WG_[ua]), request, result);
          if (result.isCollision()) {
            double depth = 0.0;
            for (size_t c = 0; c < result.numContacts(); ++c) {
              depth = std::max(depth, result.getContact(c).penetration_depth);
            }
            sampled_penetration(sa, d);
            value = std::min(value, std::min({d.phi, -depth, kTouchingOverlap}));
            break;
          }
          fcl::DistanceRequestd distance_request(true, false, 0.0, 0.0, 1e-8, fcl::GST_INDEP);
          fcl::DistanceResultd distance_result;
          fcl::distance(scene.object_geometry().get(), to_fcl(scene.X_WO()),
                        data.shape->geometry.get(), to_fcl(X_WG_[ua]), distance_request,
                        distance_result);
          const bool inside = scene.object()->signed_distance(
                                  scene.X_OW() * (X_WG_[ua] * data.aabb_center_G)) < 0.0;
          if (inside) {
            sampled_penetration(sa, d);
            value = std::min(value, std::min(d.phi, kTouchingOverlap));
          } else {
            value = std::min(value, distance_result.min_distance);
          }
          break;
        }
      }
    }
    phi[k] = value;
  }
}

}  // namespace frogger
