#include "refine/edge_margin.hpp"

namespace frogger {

double edge_margin_value(const ObjectModel& object, const Eigen::Vector3d& p_OC, const Eigen::Vector3d& n_OC,
                         double r) {
  return r + object.signed_distance(edge_ball_centre(p_OC, n_OC, r));
}

double edge_margin_with_gradient(const ObjectModel& object, const Eigen::Vector3d& p_OC,
                                 const Eigen::Vector3d& n_OC, const Eigen::Ref<const Eigen::Matrix3d>& dn_dp,
                                 double r, SdfResult& scratch, Eigen::Ref<Eigen::RowVector3d> dg_dp) {
  // Only the distance and its exact gradient at c are needed: no Hessian, no generator.
  SdfQueryOptions options;
  options.hessian = HessianMethod::kNone;
  object.query(edge_ball_centre(p_OC, n_OC, r), options, scratch);
  const Eigen::RowVector3d ds_dc = scratch.gradient.transpose();
  dg_dp.noalias() = ds_dc + r * (ds_dc * dn_dp);
  return r + scratch.distance;
}

}  // namespace frogger
