#include "sim/squeeze.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "common/error.hpp"
#include "object/sdf_query.hpp"
#include "robot/kinematics.hpp"
#include "robot/kinematics_data.hpp"
#include "sim/sim_scene_spec.hpp"

namespace frogger {

Eigen::VectorXd squeeze_configuration(const RobotModel& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Matrix3d& R_ref, const ObjectModel& object,
                                      const Eigen::Isometry3d& X_WO, double depth) {
  return squeeze_configuration(robot, q, R_ref, object, X_WO,
                               Eigen::VectorXd::Constant(static_cast<Eigen::Index>(robot.fingertips().size()), depth));
}

Eigen::VectorXd squeeze_configuration(const RobotModel& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Matrix3d& R_ref, const ObjectModel& object,
                                      const Eigen::Isometry3d& X_WO, const Eigen::Ref<const Eigen::VectorXd>& depths) {
  require(depths.size() == static_cast<Eigen::Index>(robot.fingertips().size()),
          "squeeze_configuration: depths has " + std::to_string(depths.size()) + " entries, robot has " +
              std::to_string(robot.fingertips().size()) + " fingertips");
  require(q.size() == robot.nq(), "squeeze_configuration: q has " + std::to_string(q.size()) +
                                      " entries, robot has nq = " + std::to_string(robot.nq()));
  KinematicsData kinematics(robot);
  kinematics.R_ref = R_ref;
  forward_kinematics(robot, kinematics, q);

  const std::vector<bool> servo = servo_coordinates(robot);
  std::vector<int> columns;
  for (int c = 0; c < robot.nq(); ++c) {
    if (servo[static_cast<size_t>(c)]) columns.push_back(c);
  }
  const auto n = static_cast<Eigen::Index>(columns.size());
  const auto nc = static_cast<Eigen::Index>(robot.fingertips().size());
  if (n == 0 || depths.isZero(0.0)) return q;

  // Rows: 3 per fingertip (the push), then the couplings with a heavy weight (A Δq = 0).
  const auto nr = static_cast<Eigen::Index>(robot.couplings().size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * nc + nr, n);
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(3 * nc + nr);
  Eigen::Matrix3Xd J_tip(3, robot.nq());
  SdfResult sdf;
  SdfQueryOptions sdf_options;
  sdf_options.hessian = HessianMethod::kNone;
  for (Eigen::Index i = 0; i < nc; ++i) {
    const Fingertip& tip = robot.fingertips()[static_cast<size_t>(i)];
    const Eigen::Vector3d p_WC = point_position(kinematics, tip.link, tip.p_LC);
    object.query(X_WO.inverse() * p_WC, sdf_options, sdf);
    const Eigen::Vector3d n_W = -(X_WO.linear() * sdf.gradient).normalized();  // inward
    point_jacobian(robot, kinematics, tip.link, tip.p_LC, J_tip);
    for (Eigen::Index k = 0; k < n; ++k) J.block<3, 1>(3 * i, k) = J_tip.col(columns[static_cast<size_t>(k)]);
    dx.segment<3>(3 * i) = depths[i] * n_W;
  }
  constexpr double kCouplingWeight = 100.0;
  for (Eigen::Index r = 0; r < nr; ++r) {
    for (Eigen::Index k = 0; k < n; ++k) {
      J(3 * nc + r, k) = kCouplingWeight * robot.coupling_A()(r, columns[static_cast<size_t>(k)]);
    }
  }
  // Damped least squares, Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ Δx, in the n × n form.
  constexpr double kDamping = 1e-3;
  const Eigen::MatrixXd H = J.transpose() * J + kDamping * kDamping * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd dq = H.ldlt().solve(J.transpose() * dx);
  Eigen::VectorXd q_squeeze = q;
  for (Eigen::Index k = 0; k < n; ++k) {
    const int c = columns[static_cast<size_t>(k)];
    q_squeeze[c] = std::clamp(q[c] + dq[k], robot.q_lower()[c], robot.q_upper()[c]);
  }
  return q_squeeze;
}

}  // namespace frogger
