#include "metrics/wrench_matrix.hpp"

#include <string>

#include "common/error.hpp"

namespace frogger {
namespace {

// Total derivative of G_i with respect to p_i along the surface: E_a = dG/dp_a + sum_c dG/dn_c
// dn_c/dp_a.
Matrix63 total_grasp_derivative(const GraspMapData& grasp, const Eigen::Matrix3d& dn_dp,
                                int contact, int a) {
  const size_t base = static_cast<size_t>(3 * contact);
  Matrix63 E = grasp.dG_dp[base + static_cast<size_t>(a)];
  for (int c = 0; c < 3; ++c) E += dn_dp(c, a) * grasp.dG_dn[base + static_cast<size_t>(c)];
  return E;
}

}  // namespace

void validate_contact_kinematics(const char* context, const ContactKinematics& kinematics,
                                 int num_contacts) {
  // Built only on failure: validation runs on every evaluation and must not allocate.
  const auto where = [context] { return std::string(context); };
  if (!(kinematics.dn_dp.cols() == 3 * num_contacts))
    throw InputError(where() + ": field 'dn_dp' must be 3 x " + std::to_string(3 * num_contacts) +
                     ", got 3 x " + std::to_string(kinematics.dn_dp.cols()));
  if (!(kinematics.J.rows() == 3 * num_contacts))
    throw InputError(where() + ": field 'J' must have " + std::to_string(3 * num_contacts) +
                     " rows, got " + std::to_string(kinematics.J.rows()));
  if (!(kinematics.dn_dp.allFinite())) throw InputError(where() + ": field 'dn_dp' is not finite");
  if (!(kinematics.J.allFinite())) throw InputError(where() + ": field 'J' is not finite");
}

void compute_wrench_matrix(const FrictionPyramid& pyramid,
                           const Eigen::Ref<const Eigen::Matrix3Xd>& p_OC,
                           const Eigen::Ref<const Eigen::Matrix3Xd>& n_OC, bool with_derivatives,
                           WrenchMatrixData& data) {
  compute_grasp_map(p_OC, n_OC, with_derivatives, data.grasp);
  const int nc = data.grasp.num_contacts();
  const int ns = pyramid.num_sides();
  data.W.resize(6, nc * ns);
  for (int i = 0; i < nc; ++i) {
    data.W.middleCols(i * ns, ns).noalias() = data.grasp.G.middleCols<3>(3 * i) * pyramid.edges_C();
  }
}

void wrench_block_derivatives(const FrictionPyramid& pyramid, const WrenchMatrixData& data,
                              int contact,
                              std::array<Eigen::Matrix<double, 6, Eigen::Dynamic>, 3>& dWi_dp,
                              std::array<Eigen::Matrix<double, 6, Eigen::Dynamic>, 3>& dWi_dn) {
  if (!(data.grasp.has_derivatives))
    throw InputError("wrench_block_derivatives: wrench matrix was computed without derivatives");
  if (!(contact >= 0 && contact < data.grasp.num_contacts()))
    throw InputError("wrench_block_derivatives: field 'contact' out of range: " +
                     std::to_string(contact));
  for (size_t a = 0; a < 3; ++a) {
    const size_t k = static_cast<size_t>(3 * contact) + a;
    dWi_dp[a].noalias() = data.grasp.dG_dp[k] * pyramid.edges_C();
    dWi_dn[a].noalias() = data.grasp.dG_dn[k] * pyramid.edges_C();
  }
}

void wrench_matrix_jacobian_q(const FrictionPyramid& pyramid, const WrenchMatrixData& data,
                              const ContactKinematics& kinematics, Eigen::MatrixXd& dvecW_dq) {
  const GraspMapData& grasp = data.grasp;
  if (!(grasp.has_derivatives))
    throw InputError("wrench_matrix_jacobian_q: wrench matrix was computed without derivatives");
  const int nc = grasp.num_contacts();
  validate_contact_kinematics("wrench_matrix_jacobian_q", kinematics, nc);
  const int ns = pyramid.num_sides();
  const Eigen::Index n = kinematics.J.cols();
  dvecW_dq.resize(6 * nc * ns, n);
  // Column a of M holds vec(E_a F): the derivative of vec(W_i) along p_{i,a} on the surface.
  Eigen::Matrix<double, Eigen::Dynamic, 3> M(6 * ns, 3);
  Eigen::Matrix<double, 6, Eigen::Dynamic> EF(6, ns);
  for (int i = 0; i < nc; ++i) {
    const Eigen::Matrix3d dn_dp = kinematics.dn_dp.middleCols<3>(3 * i);
    for (int a = 0; a < 3; ++a) {
      EF.noalias() = total_grasp_derivative(grasp, dn_dp, i, a) * pyramid.edges_C();
      M.col(a) = Eigen::Map<const Eigen::VectorXd>(EF.data(), 6 * ns);
    }
    dvecW_dq.middleRows(6 * ns * i, 6 * ns).noalias() = M * kinematics.J.middleRows<3>(3 * i);
  }
}

void grasp_map_jacobian_q(const GraspMapData& grasp, const ContactKinematics& kinematics,
                          Eigen::MatrixXd& dvecG_dq) {
  if (!(grasp.has_derivatives))
    throw InputError("grasp_map_jacobian_q: grasp map was computed without derivatives");
  const int nc = grasp.num_contacts();
  validate_contact_kinematics("grasp_map_jacobian_q", kinematics, nc);
  dvecG_dq.resize(18 * nc, kinematics.J.cols());
  Eigen::Matrix<double, 18, 3> M;
  for (int i = 0; i < nc; ++i) {
    const Eigen::Matrix3d dn_dp = kinematics.dn_dp.middleCols<3>(3 * i);
    for (int a = 0; a < 3; ++a) {
      const Matrix63 E = total_grasp_derivative(grasp, dn_dp, i, a);
      M.col(a) = Eigen::Map<const Eigen::Matrix<double, 18, 1>>(E.data());
    }
    dvecG_dq.middleRows(18 * i, 18).noalias() = M * kinematics.J.middleRows<3>(3 * i);
  }
}

}  // namespace frogger
