#pragma once
// The paper's grasp controller (method.md §10, its App. B) on a SimScene whose hand joints are
// torque motors (SimOptions::pickup_controller = kGraspController). Every control step:
//
//   τ = J_cᵀ f* + N(J_c)ᵀ [K_p (q* − q) − K_d q̇] + τ_g                  (hand joints only)
//
// - Contacts: one per fingertip, at the closest point of the object's surface (our SDF, at the
//   object's current MuJoCo pose) to the fingertip's contact point c_i, with the SDF's inward
//   normal there and the contact frame of the metric (contact_frame()). The controller uses
//   the planned fingertips whether or not MuJoCo reports them touching.
// - J_c: the stacked translational Jacobians of the fingertip contact points (MuJoCo's
//   mj_jacSite), hand columns only; N = I − J_c⁺ J_c with a damped pseudo-inverse, applied as
//   u − J_cᵀ (J_c J_cᵀ + λ² I)⁻¹ J_c u (symmetric, so N = Nᵀ).
// - τ_g: quasi-static gravity compensation of the hand links the fingers move, −Σ_b J_bᵀ m_b g
//   (mj_jacBodyCom at each link's centre of mass); zero when gravity does not act on them.
// - f* from GraspForceQp: min ‖S(G f − w_des)‖² within the friction pyramid
//   (SimOptions::controller_friction_coefficient), f_n ≥ f_min, |τ| ≤ joint_torque_limit. G maps
//   the contact forces to the wrench on the object about its centre of mass, in the world frame.
// - w_des (world frame, about the centre of mass) = −m g + [K_p e_p + K_d ė_p; K_R e_R + D_R ė_R]
//   (SimOptions::controller_position_* / controller_rotation_*, the paper's 50 and 5): e_p the
//   centre of mass error, e_R = log(R_des R_WOᵀ) (world rotation vector), ė from MuJoCo's
//   velocities (mj_objectVelocity) of the object and of the palm: the desired pose moves with
//   the palm, so the desired velocity is that of the palm's frame at the object's centre of mass.
// - Base-acceleration feed-forward (SimOptions::controller_base_acceleration_feedforward): the
//   desired pose moves rigidly with the hand base, whose acceleration (a_B, α) the trajectory
//   gives (set_base_acceleration). The hand joints get the inverse dynamics of the fingers at
//   rest relative to the palm, [M (q̈_B, 0) + c]_hand (M, c = qfrc_bias from MuJoCo, links and
//   armature), added unprojected like τ_g, so the fingers' own inertia follows the palm instead
//   of loading the grasp; w_des gets the object's share, [m a_des; I_W α + ω × I_W ω], a_des
//   the acceleration of the palm-fixed point at the centre of mass. Without it, in a shake the
//   fingers' d'Alembert forces (tens of times the object's for a light object) act on the
//   object against a PD whose stiffness is only the object's inertia × ω².
// All buffers are sized in the constructor; control() allocates nothing of its own, only
// DenseActiveSetQp's objective temporary, once per QP solve
// (tests/unit/sim/test_grasp_controller_allocation.cpp counts).

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "object/sdf_query.hpp"
#include "sim/grasp_force_qp.hpp"
#include "sim/sim_scene.hpp"

namespace frogger {

class GraspController {
 public:
  /// InputError unless the scene's options select the grasp controller.
  explicit GraspController(const SimScene& scene);

  /// The hand base's commanded acceleration (its origin's, world frame; angular, world frame),
  /// from the base trajectory; zero until set. Used with
  /// SimOptions::controller_base_acceleration_feedforward.
  void set_base_acceleration(const Eigen::Vector3d& a_WB, const Eigen::Vector3d& alpha_W);

  /// The desired object pose from now on: the object's current pose relative to the palm.
  void hold_current_pose(const mjData& data);

  /// Writes the hand torques into data.ctrl for the object's gravity `g_W` (acting on its
  /// centre of mass) and, when `hand_gravity`, on the hand links; `ramp` ∈ [0, 1] scales the
  /// contact forces (f_min and w_des) while the grasp closes. Uses data's kinematics
  /// (mj_forward or the last mj_step's).
  void control(mjData& data, const Eigen::Vector3d& g_W, bool hand_gravity, double ramp);

  /// Bodies the hand joints move (for the hand's gravity), and their masses.
  const std::vector<int>& hand_bodies() const { return hand_bodies_; }

  double object_mass() const { return mass_; }
  /// f_min at ramp 1 (N).
  double min_normal_force() const { return parameters_.min_normal_force; }
  const GraspForceQpResult& last_qp() const { return *last_qp_; }
  /// w_des of the last control() (world frame, force; torque about the centre of mass), ramped.
  const Eigen::VectorXd& desired_wrench() const { return w_des_; }
  /// G f* − w_des of the last control(): the part of the desired wrench the contact forces
  /// could not produce within the friction pyramids, f_min and the torque limits (world frame;
  /// force in N, torque about the centre of mass in N m). Allocates nothing.
  Eigen::Matrix<double, 6, 1> wrench_residual() const;

 private:
  const SimScene& scene_;
  const mjModel& model_;
  const SimOptions& options_;
  int nc_ = 0;
  int nj_ = 0;
  std::vector<int> joint_qpos_, joint_dof_, joint_actuator_;
  std::vector<int> hand_bodies_;
  Eigen::VectorXd q_star_;
  double mass_ = 0.0;
  Eigen::Matrix3d I_body_ = Eigen::Matrix3d::Zero();  // about the centre of mass, in its principal frame
  Eigen::Isometry3d X_PO_ref_ = Eigen::Isometry3d::Identity();
  GraspForceQpParameters parameters_;
  GraspForceQp qp_;
  const GraspForceQpResult* last_qp_ = nullptr;
  GraspForceQpResult no_solve_;
  // Workspace.
  SdfQueryOptions sdf_options_;
  SdfResult sdf_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jac_;  // 3 × nv
  Eigen::MatrixXd G_, A_, J_, M_;
  Eigen::LDLT<Eigen::MatrixXd> M_ldlt_;
  Eigen::VectorXd w_des_, tau0_, u_, Ju_, y_, tau_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M_full_;  // nv × nv, MuJoCo's layout
  Eigen::Vector3d a_WB_ = Eigen::Vector3d::Zero(), alpha_W_ = Eigen::Vector3d::Zero();
};

}  // namespace frogger
