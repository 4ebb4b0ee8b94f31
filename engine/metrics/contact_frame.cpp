#include "metrics/contact_frame.hpp"

#include <Eigen/Geometry>

#include "common/skew.hpp"

namespace frogger {

const Eigen::Vector3d& contact_frame_reference(const Eigen::Vector3d& n_O) {
  const Eigen::Vector3d& zeta = kContactFrameReference;
  // sin(angle) = ||n x zeta|| / (||n|| ||zeta||); robust for both parallel and antiparallel n.
  const double sine = n_O.cross(zeta).norm() / (n_O.norm() * zeta.norm());
  return sine < kContactFrameParallelSine ? kContactFrameFallbackReference : kContactFrameReference;
}

Eigen::Matrix3d contact_frame(const Eigen::Vector3d& n_O) {
  const Eigen::Vector3d& zeta = contact_frame_reference(n_O);
  const Eigen::Vector3d z = zeta - n_O.dot(zeta) * n_O;
  const Eigen::Vector3d t_x = z.normalized();
  Eigen::Matrix3d R_OC;
  R_OC.col(0) = t_x;
  R_OC.col(1) = n_O.cross(t_x);
  R_OC.col(2) = n_O;
  return R_OC;
}

void contact_frame_with_derivative(const Eigen::Vector3d& n_O, Eigen::Matrix3d& R_OC,
                                   std::array<Eigen::Matrix3d, 3>& dR_dn) {
  const Eigen::Vector3d& zeta = contact_frame_reference(n_O);
  const Eigen::Vector3d z = zeta - n_O.dot(zeta) * n_O;
  const double z_norm = z.norm();
  const Eigen::Vector3d t_x = z / z_norm;
  R_OC.col(0) = t_x;
  R_OC.col(1) = n_O.cross(t_x);
  R_OC.col(2) = n_O;

  // dz/dn = -(n zeta^T + (n.zeta) I);  dt_x/dz = (I - t_x t_x^T)/||z||;
  // dt_y/dn = [n]x dt_x/dn - [t_x]x.
  const Eigen::Matrix3d dz_dn =
      -(n_O * zeta.transpose() + n_O.dot(zeta) * Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d dtx_dn =
      (Eigen::Matrix3d::Identity() - t_x * t_x.transpose()) * dz_dn / z_norm;
  const Eigen::Matrix3d dty_dn = skew(n_O) * dtx_dn - skew(t_x);
  for (int a = 0; a < 3; ++a) {
    dR_dn[a].col(0) = dtx_dn.col(a);
    dR_dn[a].col(1) = dty_dn.col(a);
    dR_dn[a].col(2) = Eigen::Vector3d::Unit(a);
  }
}

std::array<Eigen::Matrix3d, 3> contact_frame_derivative(const Eigen::Vector3d& n_O) {
  Eigen::Matrix3d R_OC;
  std::array<Eigen::Matrix3d, 3> dR_dn;
  contact_frame_with_derivative(n_O, R_OC, dR_dn);
  return dR_dn;
}

}  // namespace frogger
