#include "metrics/contact_chain_rule.hpp"

#include <string>

#include "common/error.hpp"
#include "metrics/wrench_matrix.hpp"

namespace frogger {

void chain_grasp_map_gradient(const GraspMapData& grasp, const Eigen::Ref<const Matrix6X>& dh_dG,
                              const ContactKinematics* kinematics, ContactGradient& out) {
  if (!(grasp.has_derivatives))
    throw InputError("chain_grasp_map_gradient: grasp map was computed without derivatives");
  const int nc = grasp.num_contacts();
  if (!(dh_dG.cols() == 3 * nc))
    throw InputError("chain_grasp_map_gradient: field 'dh_dG' must be 6 x " +
                     std::to_string(3 * nc) + ", got 6 x " + std::to_string(dh_dG.cols()));
  out.dh_dp.resize(3, nc);
  out.dh_dn.resize(3, nc);
  for (int i = 0; i < nc; ++i) {
    const auto dh_dGi = dh_dG.middleCols<3>(3 * i);
    for (int a = 0; a < 3; ++a) {
      const size_t k = static_cast<size_t>(3 * i + a);
      out.dh_dp(a, i) = dh_dGi.cwiseProduct(grasp.dG_dp[k]).sum();
      out.dh_dn(a, i) = dh_dGi.cwiseProduct(grasp.dG_dn[k]).sum();
    }
  }
  if (kinematics == nullptr) {
    out.dh_dq.resize(0);
    return;
  }
  validate_contact_kinematics("chain_grasp_map_gradient", *kinematics, nc);
  out.total_dh_dp.resize(3 * nc);
  for (int i = 0; i < nc; ++i) {
    out.total_dh_dp.segment<3>(3 * i).noalias() =
        out.dh_dp.col(i) + kinematics->dn_dp.middleCols<3>(3 * i).transpose() * out.dh_dn.col(i);
  }
  out.dh_dq.resize(kinematics->J.cols());
  out.dh_dq.noalias() = kinematics->J.transpose() * out.total_dh_dp;
}

void chain_wrench_gradient(const FrictionPyramid& pyramid, const GraspMapData& grasp,
                           const Eigen::Ref<const Matrix6X>& dh_dW,
                           const ContactKinematics* kinematics, Matrix6X& dh_dG_scratch,
                           ContactGradient& out) {
  const int nc = grasp.num_contacts();
  const int ns = pyramid.num_sides();
  if (!(dh_dW.cols() == nc * ns))
    throw InputError("chain_wrench_gradient: field 'dh_dW' must be 6 x " + std::to_string(nc * ns) +
                     ", got 6 x " + std::to_string(dh_dW.cols()));
  dh_dG_scratch.resize(6, 3 * nc);
  for (int i = 0; i < nc; ++i) {
    dh_dG_scratch.middleCols<3>(3 * i).noalias() =
        dh_dW.middleCols(i * ns, ns) * pyramid.edges_C().transpose();
  }
  chain_grasp_map_gradient(grasp, dh_dG_scratch, kinematics, out);
}

}  // namespace frogger
