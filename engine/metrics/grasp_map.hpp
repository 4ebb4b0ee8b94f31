#pragma once
// Grasp map G = [G_1 ... G_nc] (6 x 3nc), G_i = [R_i ; [p_i]x R_i], mapping contact-frame forces
// f_i to object wrenches [force; torque about the point the positions p_i are measured from —
// the object origin O for p_OC, the torque reference R for p_i − p_OR], and its contact
// derivatives.

#include <Eigen/Core>
#include <vector>

namespace frogger {

using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix63 = Eigen::Matrix<double, 6, 3>;

/// Buffers of one grasp-map evaluation; reuse across calls with the same contact count to
/// avoid allocation.
struct GraspMapData {
  Matrix6X G;                         ///< 6 x 3nc
  std::vector<Eigen::Matrix3d> R_OC;  ///< contact frames, one per contact
  /// dG_dp[3i + a] = dG_i / dp_{i,a} and dG_dn[3i + a] = dG_i / dn_{i,a} (6 x 3 each), filled
  /// only when derivatives are requested. G_i depends on contact i alone.
  std::vector<Matrix63> dG_dp;
  std::vector<Matrix63> dG_dn;
  bool has_derivatives = false;

  int num_contacts() const { return static_cast<int>(R_OC.size()); }
};

/// Fills `data` for contact positions p_OC and inward unit normals n_OC (3 x nc, object frame,
/// metres). Throws InputError on bad sizes, non-finite values or non-unit normals.
void compute_grasp_map(const Eigen::Ref<const Eigen::Matrix3Xd>& p_OC,
                       const Eigen::Ref<const Eigen::Matrix3Xd>& n_OC, bool with_derivatives,
                       GraspMapData& data);

}  // namespace frogger
