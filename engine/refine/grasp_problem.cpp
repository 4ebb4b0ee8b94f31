#include "refine/grasp_problem.hpp"

#include <limits>
#include <utility>

#include "refine/edge_margin.hpp"
#include "robot/kinematics.hpp"

namespace frogger {

GraspProblem::GraspProblem(RefineScenePtr scene)
    : scene_(std::move(scene)),
      is_frogger_(scene_->options().method == RefineMethod::kFrogger),
      edge_margin_(scene_->options().edge_margin),
      edge_margin_slack_(kEdgeMarginSlackFraction * scene_->options().tolerances.edge_margin),
      kinematics_(scene_->robot()),
      lp_(scene_->num_wrenches()) {
  const RobotModel& robot = scene_->robot();
  const int nq = robot.nq();
  const int nc = num_contacts();
  const int num_coupling = static_cast<int>(robot.coupling_A().rows());
  const int num_pairs = scene_->collision_scene()->num_constraints();
  const int num_rows = static_cast<int>(scene_->collision_scene()->solver_pairs().size());
  if (!is_frogger_) force_closure_.emplace(scene_->pyramid(), nc);
  collision_.emplace(scene_->collision_scene());

  sdf_options_.hessian = scene_->options().hessian_method;
  sdf_options_.rng = &hessian_rng_;

  J_WC_.setZero(3, nq);
  p_OC_.setZero(3, nc);
  p_RC_.setZero(3, nc);
  n_OC_.setZero(3, nc);
  contact_kinematics_.dn_dp.setZero(3, 3 * nc);
  contact_kinematics_.J.setZero(3 * nc, nq);
  dh_dG_scratch_.setZero(6, 3 * nc);
  collision_g_.setZero(num_pairs);
  collision_dg_dq_.setZero(num_pairs, nq);

  q_.setZero(nq);
  objective_gradient_.setZero(nq);
  equality_.setZero(nc + num_coupling + (is_frogger_ ? 0 : 1));
  inequality_.setZero((is_frogger_ ? 1 : 0) + (edge_margin_ > 0.0 ? nc : 0) + num_rows);
  equality_jacobian_.setZero(equality_.size(), nq);
  inequality_jacobian_.setZero(inequality_.size(), nq);
  // The coupling rows are linear: their Jacobian is A, once and for all.
  if (num_coupling > 0) equality_jacobian_.middleRows(coupling_row(), num_coupling) = robot.coupling_A();
}

int GraspProblem::force_closure_row() const {
  return is_frogger_ ? -1 : num_equalities() - 1;
}
int GraspProblem::min_weight_row() const { return is_frogger_ ? 0 : -1; }
int GraspProblem::edge_margin_row() const {
  if (!(edge_margin_ > 0.0)) return -1;
  return is_frogger_ ? 1 : 0;
}
int GraspProblem::collision_row() const {
  return (is_frogger_ ? 1 : 0) + (edge_margin_ > 0.0 ? num_contacts() : 0);
}

void GraspProblem::begin_solve(const Eigen::Matrix3d& R_ref, std::uint64_t hessian_seed) {
  kinematics_.R_ref = R_ref;
  has_point_ = false;
  lp_.clear_warm_start();
  // A fresh evaluator forgets the normals kept for zero-distance pairs (once per solve).
  collision_.emplace(scene_->collision_scene());
  hessian_rng_.seed(hessian_seed);
  num_point_evaluations_ = 0;
  num_lp_failures_ = 0;
  timings_ = {};
}

void GraspProblem::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (has_point_ && q == q_) return;
  q_ = q;
  has_point_ = true;
  ++num_point_evaluations_;
  lap_start_ = Clock::now();
  evaluate_contacts(q);
  if (is_frogger_) {
    evaluate_min_weight();
  } else {
    evaluate_force_closure();
  }
  lap(timings_.metric_s);
  evaluate_collisions();
  lap(timings_.collision_s);
}

void GraspProblem::evaluate_contacts(const Eigen::Ref<const Eigen::VectorXd>& q) {
  const RobotModel& robot = scene_->robot();
  const ObjectModel& object = scene_->object();
  const Eigen::Isometry3d& X_OW = scene_->X_OW();
  const Eigen::Matrix3d R_OW = X_OW.linear();
  forward_kinematics(robot, kinematics_, q);
  lap(timings_.kinematics_s);

  const int nc = num_contacts();
  for (int i = 0; i < nc; ++i) {
    const Fingertip& tip = robot.fingertips()[static_cast<size_t>(i)];
    const Eigen::Vector3d p_WC = point_position(kinematics_, tip.link, tip.p_LC);
    point_jacobian(robot, kinematics_, tip.link, tip.p_LC, J_WC_);
    auto J_OC = contact_kinematics_.J.middleRows<3>(3 * i);
    J_OC.noalias() = R_OW * J_WC_;
    const Eigen::Vector3d p_OC = X_OW * p_WC;
    lap(timings_.kinematics_s);
    object.query(p_OC, sdf_options_, sdf_);

    // Surface equality s(p_i) = 0 with the true gradient of the distance.
    equality_[i] = sdf_.distance;
    equality_jacobian_.row(i).noalias() = sdf_.gradient.transpose() * J_OC;

    // The normal comes from the smooth field whose Jacobian the Hessian is (kSmooth on meshes);
    // for primitives and the other methods that field is the gradient itself.
    const double field_norm = sdf_.smooth_gradient.norm();
    auto dn_dp = contact_kinematics_.dn_dp.middleCols<3>(3 * i);
    if (field_norm > 1e-12) {
      const Eigen::Vector3d n = -sdf_.smooth_gradient / field_norm;
      n_OC_.col(i) = n;
      dn_dp.noalias() = -(Eigen::Matrix3d::Identity() - n * n.transpose()) * sdf_.hessian;
      dn_dp /= field_norm;
    } else {  // degenerate field (centre of a sphere): any unit normal, no curvature term
      n_OC_.col(i) = -Eigen::Vector3d::UnitZ();
      dn_dp.setZero();
    }
    p_OC_.col(i) = p_OC;

    if (edge_margin_ > 0.0) {
      // The ball's normal is the exact gradient (edge_margin.hpp): the metric's normal and its
      // Hessian term for primitives, the face normal with ∂n/∂p = 0 on meshes.
      const int row = edge_margin_row() + i;
      const bool primitive = object.primitive() != nullptr;
      const Eigen::Matrix3d dn_ball_dp = primitive ? Eigen::Matrix3d(dn_dp) : Eigen::Matrix3d::Zero();
      Eigen::RowVector3d dg_dp;
      inequality_[row] = edge_margin_with_gradient(object, p_OC, edge_ball_normal(sdf_), dn_ball_dp, edge_margin_,
                                                   ball_sdf_, dg_dp) -
                         edge_margin_slack_;
      inequality_jacobian_.row(row).noalias() = dg_dp * J_OC;
    }
    lap(timings_.sdf_s);
  }

  const Eigen::Index num_coupling = robot.coupling_A().rows();
  if (num_coupling > 0) {
    equality_.segment(coupling_row(), num_coupling).noalias() = robot.coupling_A() * q;
    equality_.segment(coupling_row(), num_coupling) += robot.coupling_b();
  }
  // Torques about p_OR: a constant shift of the positions, so dW/dq keeps the form of §4.
  p_RC_ = p_OC_.colwise() - scene_->p_OR();
  compute_wrench_matrix(scene_->pyramid(), p_RC_, n_OC_, /*with_derivatives=*/true, wrench_);
}

void GraspProblem::evaluate_min_weight() {
  const double m = scene_->num_wrenches();
  const double l_bar = scene_->options().min_normalized_min_weight;
  // Warm start: W moves little between SLSQP steps; begin_solve() clears it per solve.
  const MinWeightResult& lp = lp_.solve(wrench_.W, /*warm_start=*/true);
  auto min_weight_row_jacobian = inequality_jacobian_.row(min_weight_row());
  if (lp.status == LpStatus::kOptimal) {
    chain_wrench_gradient(scene_->pyramid(), wrench_.grasp, lp.dl_dW, &contact_kinematics_,
                          dh_dG_scratch_, metric_gradient_);
    normalized_min_weight_ = m * lp.l;
    objective_ = -lp.l;
    objective_gradient_ = -metric_gradient_.dh_dq;
    min_weight_row_jacobian = -m * metric_gradient_.dh_dq.transpose();
  } else {
    ++num_lp_failures_;
    normalized_min_weight_ = kFailedNormalizedMinWeight;
    objective_ = -kFailedNormalizedMinWeight / m;
    objective_gradient_.setZero();
    min_weight_row_jacobian.setZero();
  }
  inequality_[min_weight_row()] = l_bar - normalized_min_weight_;
}

void GraspProblem::evaluate_force_closure() {
  const ForceClosureResidualResult& residual = force_closure_->evaluate(wrench_.grasp);
  chain_grasp_map_gradient(wrench_.grasp, residual.dh_dG, &contact_kinematics_, metric_gradient_);
  const int row = force_closure_row();
  equality_[row] = residual.h;
  equality_jacobian_.row(row) = metric_gradient_.dh_dq.transpose();
  objective_ = 0.0;
  objective_gradient_.setZero();
  normalized_min_weight_ = std::numeric_limits<double>::quiet_NaN();
}

void GraspProblem::evaluate_collisions() {
  collision_->evaluate(kinematics_, collision_g_, &collision_dg_dq_);
  // c_k = d_k − min(φ_k, a) = −g_k ≤ 0, for the pairs that can become active.
  const std::vector<int>& rows = collision_row_pairs();
  const int first = collision_row();
  for (size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Index row = first + static_cast<Eigen::Index>(r);
    inequality_[row] = -collision_g_[rows[r]];
    inequality_jacobian_.row(row) = -collision_dg_dq_.row(rows[r]);
  }
}

}  // namespace frogger
