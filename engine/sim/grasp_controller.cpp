#include "sim/grasp_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "metrics/contact_frame.hpp"

namespace frogger {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Eigen::Matrix3d body_rotation(const mjtNum* xmat) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(xmat);
}

// MuJoCo's 6-D velocity (angular; linear at the body frame origin), world orientation.
void body_velocity(const mjModel& model, const mjData& data, int body, Eigen::Vector3d& omega, Eigen::Vector3d& v) {
  mjtNum res[6];
  mj_objectVelocity(&model, &data, mjOBJ_BODY, body, res, 0);
  omega = Eigen::Vector3d(res[0], res[1], res[2]);
  v = Eigen::Vector3d(res[3], res[4], res[5]);
}

int actuated_coordinates(const SimScene& scene) {
  int count = 0;
  for (int c = 0; c < scene.spec().robot->nq(); ++c) count += scene.coordinate_actuator(c) >= 0 ? 1 : 0;
  return count;
}

}  // namespace

GraspController::GraspController(const SimScene& scene)
    : scene_(scene),
      model_(scene.model()),
      options_(scene.spec().options),
      nc_(static_cast<int>(scene.spec().robot->fingertips().size())),
      nj_(actuated_coordinates(scene)),
      qp_(nc_, nj_, options_.controller_pyramid_edges) {
  require(options_.pickup_controller == PickupController::kGraspController,
          "GraspController: the scene's SimOptions.pickup_controller is not grasp_controller");
  require(nc_ >= 1, "GraspController: robot '" + scene.spec().robot->name() + "' has no fingertips");
  const RobotModel& robot = *scene.spec().robot;
  q_star_.resize(nj_);
  for (int c = 0; c < robot.nq(); ++c) {
    if (scene.coordinate_actuator(c) < 0) continue;
    q_star_[static_cast<Eigen::Index>(joint_dof_.size())] = scene.spec().q[c];
    joint_qpos_.push_back(scene.coordinate_qpos(c));
    joint_dof_.push_back(scene.coordinate_dof(c));
    joint_actuator_.push_back(scene.coordinate_actuator(c));
  }

  // Bodies moved by a hand joint: a hand joint's body or any of its descendants.
  std::vector<bool> moved(static_cast<size_t>(model_.nbody), false);
  for (int k = 0; k < nj_; ++k) moved[static_cast<size_t>(model_.dof_bodyid[joint_dof_[static_cast<size_t>(k)]])] = true;
  for (int b = 1; b < model_.nbody; ++b) {  // MuJoCo orders parents before children
    if (moved[static_cast<size_t>(model_.body_parentid[b])]) moved[static_cast<size_t>(b)] = true;
  }
  for (int b : scene.robot_bodies()) {
    if (moved[static_cast<size_t>(b)] && model_.body_mass[b] > 0.0) hand_bodies_.push_back(b);
  }

  const int object = scene.object_body();
  mass_ = model_.body_mass[object];
  I_body_ = Eigen::Vector3d(model_.body_inertia[3 * object], model_.body_inertia[3 * object + 1],
                            model_.body_inertia[3 * object + 2])
                .asDiagonal();
  const double mu = options_.controller_friction_coefficient;
  parameters_.friction_coefficient = mu;
  parameters_.pyramid_edges = options_.controller_pyramid_edges;
  // The paper's rule: 1 N per fingertip, 0.25 N for an object of at most 10 g; optionally at
  // least a multiple of each fingertip's share of the weight carried by friction.
  const double f_rule = mass_ <= options_.controller_light_object_mass_kg ? options_.controller_light_min_normal_force_n
                                                                          : options_.controller_min_normal_force_n;
  parameters_.min_normal_force =
      std::max(f_rule, options_.controller_min_normal_force_load_factor * mass_ * options_.gravity / (mu * nc_));
  parameters_.torque_limit = options_.joint_torque_limit;
  // L: as given, or the object's radius of gyration about its centre of mass, sqrt(tr I / 2m)
  // (0.77 r for a ball of radius r): torque residuals / L weigh like force residuals.
  parameters_.torque_length = options_.controller_torque_weight_length_m > 0.0
                                  ? options_.controller_torque_weight_length_m
                                  : std::max(std::sqrt(I_body_.trace() / (2.0 * mass_)), 1e-3);
  parameters_.regularization = options_.controller_regularization;
  parameters_.slack_penalty = options_.controller_torque_slack_penalty;

  sdf_options_.hessian = HessianMethod::kNone;
  jac_.resize(3, model_.nv);
  G_.resize(6, 3 * nc_);
  A_.resize(nj_, 3 * nc_);
  J_.resize(3 * nc_, nj_);
  M_.setIdentity(3 * nc_, 3 * nc_);
  // Sizes the factorization's storage once. (Assigning a fresh LDLT(n) would copy its
  // uninitialised `info` field: undefined behaviour that UBSan reports.)
  M_ldlt_.compute(M_);
  w_des_.resize(6);
  M_full_.resize(model_.nv, model_.nv);
  tau0_.resize(nj_);
  u_.resize(nj_);
  Ju_.resize(3 * nc_);
  y_.resize(3 * nc_);
  tau_.resize(nj_);
  no_solve_.f = Eigen::VectorXd::Zero(3 * nc_);
  last_qp_ = &no_solve_;
}

void GraspController::set_base_acceleration(const Eigen::Vector3d& a_WB, const Eigen::Vector3d& alpha_W) {
  a_WB_ = a_WB;
  alpha_W_ = alpha_W;
}

void GraspController::hold_current_pose(const mjData& data) {
  X_PO_ref_ = scene_.palm_pose(data).inverse() * scene_.object_pose(data);
}

Eigen::Matrix<double, 6, 1> GraspController::wrench_residual() const {
  Eigen::Matrix<double, 6, 1> r = -w_des_;
  if (last_qp_ != &no_solve_) r.noalias() += G_ * last_qp_->f;
  return r;
}

void GraspController::control(mjData& data, const Eigen::Vector3d& g_W, bool hand_gravity, double ramp) {
  ramp = std::clamp(ramp, 0.0, 1.0);
  const int object = scene_.object_body();
  const ObjectModel& object_model = *scene_.spec().object;
  const Eigen::Isometry3d X_WO = scene_.object_pose(data);
  const Eigen::Vector3d p_WOcm(data.xipos[3 * object], data.xipos[3 * object + 1], data.xipos[3 * object + 2]);

  // Contacts: G (wrench about the centre of mass), J_c and A = J_cᵀ R.
  for (int i = 0; i < nc_; ++i) {
    const int site = scene_.tip_site(i);
    const Eigen::Vector3d p_WT(data.site_xpos[3 * site], data.site_xpos[3 * site + 1], data.site_xpos[3 * site + 2]);
    object_model.query(X_WO.inverse() * p_WT, sdf_options_, sdf_);
    const Eigen::Vector3d n_O = -sdf_.gradient.normalized();
    const Eigen::Matrix3d R_WC = X_WO.linear() * contact_frame(n_O);
    const Eigen::Vector3d p_WC = X_WO * sdf_.closest_point;
    G_.block<3, 3>(0, 3 * i) = R_WC;
    G_.block<3, 3>(3, 3 * i) = skew(p_WC - p_WOcm) * R_WC;
    mj_jacSite(&model_, &data, jac_.data(), nullptr, site);
    for (int k = 0; k < nj_; ++k) J_.block<3, 1>(3 * i, k) = jac_.col(joint_dof_[static_cast<size_t>(k)]);
    A_.middleCols<3>(3 * i).noalias() = J_.middleRows<3>(3 * i).transpose() * R_WC;
  }

  // Null-space PD toward q*: N u = u − J_cᵀ (J_c J_cᵀ + λ² I)⁻¹ J_c u.
  for (int k = 0; k < nj_; ++k) {
    const auto kk = static_cast<size_t>(k);
    u_[k] = options_.controller_null_stiffness * (q_star_[k] - data.qpos[joint_qpos_[kk]]) -
            options_.controller_null_damping * data.qvel[joint_dof_[kk]];
  }
  M_.noalias() = J_ * J_.transpose();
  M_.diagonal().array() += options_.controller_pinv_damping_m * options_.controller_pinv_damping_m;
  M_ldlt_.compute(M_);
  Ju_.noalias() = J_ * u_;
  y_ = M_ldlt_.solve(Ju_);
  tau0_ = u_;
  tau0_.noalias() -= J_.transpose() * y_;

  // Quasi-static gravity compensation of the hand links: −Σ J_bᵀ m_b g.
  if (hand_gravity) {
    for (int b : hand_bodies_) {
      mj_jacBodyCom(&model_, &data, jac_.data(), nullptr, b);
      for (int k = 0; k < nj_; ++k) {
        tau0_[k] -= model_.body_mass[b] * jac_.col(joint_dof_[static_cast<size_t>(k)]).dot(g_W);
      }
    }
  }

  // Feed-forward of the base's acceleration: the hand's inverse dynamics for its joints at rest
  // relative to the palm, [M (q̈_base, 0) + c]_hand (qfrc_bias: no gravity in the model).
  const Eigen::Isometry3d X_WP = scene_.palm_pose(data);
  const int base = scene_.base_body();
  const Eigen::Matrix3d R_WB = body_rotation(data.xmat + 9 * base);
  const Eigen::Vector3d p_WB(data.xpos[3 * base], data.xpos[3 * base + 1], data.xpos[3 * base + 2]);
  if (options_.controller_base_acceleration_feedforward) {
    mj_fullM(&model_, M_full_.data(), data.qM);
    const int bdof = model_.body_dofadr[base];
    Eigen::Matrix<double, 6, 1> qacc_b;
    qacc_b.head<3>() = a_WB_;                       // free joint: linear, world frame
    qacc_b.tail<3>() = R_WB.transpose() * alpha_W_;  // angular, base frame
    for (int k = 0; k < nj_; ++k) {
      const int dof = joint_dof_[static_cast<size_t>(k)];
      tau0_[k] += M_full_.row(dof).segment<6>(bdof).dot(qacc_b) + data.qfrc_bias[dof];
    }
  }

  // w_des: cancel the object's weight, PD on its pose relative to the palm-carried reference.
  const Eigen::Isometry3d X_WO_des = X_WP * X_PO_ref_;
  const Eigen::Vector3d p_cm_O(model_.body_ipos[3 * object], model_.body_ipos[3 * object + 1],
                               model_.body_ipos[3 * object + 2]);
  const Eigen::Vector3d e_p = X_WO_des * p_cm_O - p_WOcm;
  const Eigen::AngleAxisd e_R_axis(X_WO_des.linear() * X_WO.linear().transpose());
  const Eigen::Vector3d e_R = e_R_axis.angle() * e_R_axis.axis();
  Eigen::Vector3d omega_O, v_O, omega_P, v_P;
  body_velocity(model_, data, object, omega_O, v_O);
  body_velocity(model_, data, scene_.palm_body(), omega_P, v_P);
  const Eigen::Vector3d v_Ocm = v_O + omega_O.cross(p_WOcm - X_WO.translation());
  const Eigen::Vector3d v_des = v_P + omega_P.cross(p_WOcm - X_WP.translation());
  const Eigen::Matrix3d R_WI = body_rotation(data.ximat + 9 * object);
  const Eigen::Matrix3d I_W = R_WI * I_body_ * R_WI.transpose();
  // Damping of the velocity relative to the palm (ours), or of the world velocity (the paper's
  // code: it brakes the object against the lift itself).
  const bool world = options_.controller_damp_world_velocity;
  const Eigen::Vector3d e_v = world ? Eigen::Vector3d(-v_Ocm) : Eigen::Vector3d(v_des - v_Ocm);
  const Eigen::Vector3d e_w = world ? Eigen::Vector3d(-omega_O) : Eigen::Vector3d(omega_P - omega_O);
  w_des_.head<3>() = -mass_ * g_W + options_.controller_position_stiffness * e_p + options_.controller_position_damping * e_v;
  w_des_.tail<3>() = options_.controller_rotation_stiffness * e_R + options_.controller_rotation_damping * e_w;
  if (options_.controller_base_acceleration_feedforward) {
    // The desired pose moves rigidly with the base: its acceleration at the centre of mass.
    const Eigen::Vector3d r = p_WOcm - p_WB;
    const Eigen::Vector3d a_des = a_WB_ + alpha_W_.cross(r) + omega_P.cross(omega_P.cross(r));
    w_des_.head<3>() += mass_ * a_des;
    w_des_.tail<3>() += I_W * alpha_W_ + omega_P.cross(I_W * omega_P);
  }
  w_des_ *= ramp;

  GraspForceQpParameters parameters = parameters_;
  parameters.min_normal_force *= ramp;
  last_qp_ = &qp_.solve(G_, w_des_, A_, tau0_, parameters);
  tau_ = tau0_;
  tau_.noalias() += A_ * last_qp_->f;
  for (int k = 0; k < nj_; ++k) {
    data.ctrl[joint_actuator_[static_cast<size_t>(k)]] =
        std::clamp(tau_[k], -options_.joint_torque_limit, options_.joint_torque_limit);
  }
}

}  // namespace frogger
