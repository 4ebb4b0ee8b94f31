#include "metrics/grasp_map.hpp"

#include <array>

#include "metrics/contact_frame.hpp"
#include "metrics/contact_input.hpp"
#include "common/skew.hpp"

namespace frogger {

void compute_grasp_map(const Eigen::Ref<const Eigen::Matrix3Xd>& p_OC,
                       const Eigen::Ref<const Eigen::Matrix3Xd>& n_OC, bool with_derivatives,
                       GraspMapData& data) {
  validate_contacts("compute_grasp_map", p_OC, n_OC);
  const Eigen::Index nc = p_OC.cols();
  data.G.resize(6, 3 * nc);
  data.R_OC.resize(static_cast<size_t>(nc));
  data.has_derivatives = with_derivatives;
  if (with_derivatives) {
    data.dG_dp.resize(static_cast<size_t>(3 * nc));
    data.dG_dn.resize(static_cast<size_t>(3 * nc));
  }
  std::array<Eigen::Matrix3d, 3> dR_dn;
  for (Eigen::Index i = 0; i < nc; ++i) {
    const Eigen::Vector3d p = p_OC.col(i);
    Eigen::Matrix3d& R = data.R_OC[static_cast<size_t>(i)];
    contact_frame_with_derivative(n_OC.col(i), R, dR_dn);
    const Eigen::Matrix3d p_skew = skew(p);
    data.G.block<3, 3>(0, 3 * i) = R;
    data.G.block<3, 3>(3, 3 * i).noalias() = p_skew * R;
    if (!with_derivatives) continue;
    for (int a = 0; a < 3; ++a) {
      // d([p]x R)/dp_a = [e_a]x R ; dG/dn_a = [dR_a ; [p]x dR_a].
      Matrix63& dp = data.dG_dp[static_cast<size_t>(3 * i + a)];
      dp.topRows<3>().setZero();
      dp.bottomRows<3>().noalias() = skew(Eigen::Vector3d::Unit(a)) * R;
      Matrix63& dn = data.dG_dn[static_cast<size_t>(3 * i + a)];
      dn.topRows<3>() = dR_dn[static_cast<size_t>(a)];
      dn.bottomRows<3>().noalias() = p_skew * dR_dn[static_cast<size_t>(a)];
    }
  }
}

}  // namespace frogger
