#pragma once
// The edge-margin ("inscribed ball") contact constraint: a fingertip contact must sit where a
// ball of radius r, tangent at the contact on the inside, fits inside the object. With p_OC the
// contact point and n_OC the inward unit normal, both in O:
//
//     c = p_OC + r n_OC            the ball's centre
//     g = r + s(c) ≤ 0             the ball lies inside the object
//
// On a flat face or a convex surface of curvature radius ≥ r, g = 0; within r of a convex edge
// or tip |s(c)| < r, so g > 0; concave corners give g ≤ 0. On a box it says "at least r from
// every edge along the face". Since ‖c − p_OC‖ = r, s(c) ≥ −r whenever p_OC is on the surface:
// g ≥ 0 there, so the constraint behaves like an equality on smooth parts and only pushes
// contacts off edges. Walls thinner than 2r fail it everywhere (the ball does not fit).
//
// The normal n is the exact SDF gradient at the contact (−∇s/‖∇s‖: the face normal on a mesh),
// not the smooth field the metric uses: that field interpolates vertex normals, so it turns by
// up to 45° over the last triangle before a mesh edge and rounds the edge off — on a box mesh
// with 4 mm edges a contact 1 mm from an edge got g = 0.75 mm instead of 3 mm with r = 4 mm,
// within tolerance. For primitives both are the same field.
//
// Derivative: dc/dp = I + r ∂n/∂p and dg/dp = ∇s(c)ᵀ dc/dp, with the exact SDF gradient at c
// (r inside, where it is smooth away from the medial axis). ∂n/∂p is the exact Hessian term for
// primitives; on a mesh the face normal is constant over each face, ∂n/∂p = 0 there (off the
// surface in an edge or vertex region the gradient turns about the feature: that term is left
// out, those points are transient steps of the solver).

#include <Eigen/Core>

#include "object/object_model.hpp"
#include "object/sdf_query.hpp"

namespace frogger {

/// The solver's rows are g − δ ≤ 0 with δ this fraction of the check's tolerance: g ≥ 0 on the
/// surface, so g ≤ 0 alone would be active everywhere, its linearisation a copy of the surface
/// equality's (on a sphere g = s(p) exactly) — SLSQP then stopped early (XTOL after ~100
/// evaluations instead of ~500, m·l* 0.84 → 0.67 on the sphere). With δ > 0 the rows are
/// inactive on smooth parts and g ≤ δ still passes the check (g ≤ tolerance).
inline constexpr double kEdgeMarginSlackFraction = 0.5;

/// c = p + r n: the centre of the ball of radius r tangent at p (n the inward unit normal).
inline Eigen::Vector3d edge_ball_centre(const Eigen::Vector3d& p_OC, const Eigen::Vector3d& n_OC, double r) {
  return p_OC + r * n_OC;
}

/// n at a contact from its SDF query: the inward exact gradient (any unit vector if it vanishes).
inline Eigen::Vector3d edge_ball_normal(const SdfResult& sdf_at_contact) {
  const double norm = sdf_at_contact.gradient.norm();
  return norm > 1e-12 ? Eigen::Vector3d(-sdf_at_contact.gradient / norm) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
}

/// g = r + s(c) at one contact (m); > 0 means the contact is within r of a convex edge or tip.
double edge_margin_value(const ObjectModel& object, const Eigen::Vector3d& p_OC, const Eigen::Vector3d& n_OC,
                         double r);

/// g and dg/dp (1 × 3, in O) at one contact, given ∂n/∂p there. `scratch` holds the SDF query
/// at the ball centre (no Hessian is computed); nothing is allocated.
double edge_margin_with_gradient(const ObjectModel& object, const Eigen::Vector3d& p_OC,
                                 const Eigen::Vector3d& n_OC, const Eigen::Ref<const Eigen::Matrix3d>& dn_dp,
                                 double r, SdfResult& scratch, Eigen::Ref<Eigen::RowVector3d> dg_dp);

}  // namespace frogger
