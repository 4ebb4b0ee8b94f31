#pragma once
// Wrench matrix W (6 x m, m = nc * ns): column i*ns + k is the primitive wrench of edge k of the
// friction pyramid at contact i, w_ik = G_i f_k = [R_i f_k ; p_i x R_i f_k] (unscaled), the
// torque about the point the positions p_i are measured from: the origin of O for p_OC, the
// torque reference R for p_RC = p_OC − p_OR (how the refiner calls it, RefineScene::p_OR()).
// Derivatives with respect to contacts and, chained, to q (a constant shift of p leaves them
// unchanged).

#include <Eigen/Core>
#include <array>

#include "metrics/contact_kinematics.hpp"
#include "metrics/friction_pyramid.hpp"
#include "metrics/grasp_map.hpp"

namespace frogger {

/// Buffers of one wrench-matrix evaluation (reused across calls; no allocation once sized).
struct WrenchMatrixData {
  GraspMapData grasp;  ///< G and its per-contact derivatives; W_i = G_i F, F = pyramid edges
  Matrix6X W;          ///< 6 x m
};

/// Fills data.W (and data.grasp) for contacts p_OC, inward unit normals n_OC (3 x nc, frame O).
/// Throws InputError on bad contacts.
void compute_wrench_matrix(const FrictionPyramid& pyramid,
                           const Eigen::Ref<const Eigen::Matrix3Xd>& p_OC,
                           const Eigen::Ref<const Eigen::Matrix3Xd>& n_OC, bool with_derivatives,
                           WrenchMatrixData& data);

/// Derivatives of contact i's column block W_i (6 x ns) with respect to p_i and n_i:
/// dWi_dp[a] = dW_i/dp_{i,a}, dWi_dn[a] = dW_i/dn_{i,a}. Needs data computed with derivatives.
void wrench_block_derivatives(const FrictionPyramid& pyramid, const WrenchMatrixData& data,
                              int contact,
                              std::array<Eigen::Matrix<double, 6, Eigen::Dynamic>, 3>& dWi_dp,
                              std::array<Eigen::Matrix<double, 6, Eigen::Dynamic>, 3>& dWi_dn);

/// d vec(W) / dq (6m x n, vec column-major: row 6j + r is W(r, j)), with
/// dW_i/dq = (dW_i/dp_i + dW_i/dn_i dn_i/dp_i) J_i. Throws InputError on kinematics sizes.
/// Allocates two small scratch matrices per call: a scalar metric's gradient is cheaper and
/// allocation-free through chain_wrench_gradient.
void wrench_matrix_jacobian_q(const FrictionPyramid& pyramid, const WrenchMatrixData& data,
                              const ContactKinematics& kinematics, Eigen::MatrixXd& dvecW_dq);

/// d vec(G) / dq (18nc x n, column-major vec of G), chained the same way.
void grasp_map_jacobian_q(const GraspMapData& grasp, const ContactKinematics& kinematics,
                          Eigen::MatrixXd& dvecG_dq);

/// Throws InputError unless kinematics fits `num_contacts` (dn_dp 3 x 3nc, J 3nc x n, finite).
void validate_contact_kinematics(const char* context, const ContactKinematics& kinematics,
                                 int num_contacts);

}  // namespace frogger
