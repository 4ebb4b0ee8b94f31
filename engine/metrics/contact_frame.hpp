#pragma once
// Contact frame C at a contact point: R_OC = [t_x t_y n] built from the inward unit normal n
// (object frame O) and a fixed generic vector, so that the frame is a smooth function of n.

#include <Eigen/Core>
#include <array>

namespace frogger {

/// Generic reference vector zeta of method.md section 2 and its fallback.
inline const Eigen::Vector3d kContactFrameReference{1.2, 2.3, 3.4};
inline const Eigen::Vector3d kContactFrameFallbackReference{3.4, 2.3, 1.2};

/// n counts as parallel to zeta when the sine of their angle is below this. Near zero the
/// derivative (I - t t^T)/||z|| blows up; 0.1 (about 5.7 deg) keeps ||z|| >= 0.1 ||zeta||. The two
/// references are about 43 deg apart, so the fallback is always far from parallel when used.
inline constexpr double kContactFrameParallelSine = 0.1;

/// Rotation R_OC = [t_x t_y n] of the contact frame in the object frame, for a unit normal n_O:
///   z = zeta - (n . zeta) n,  t_x = z / ||z||,  t_y = n x t_x.
/// zeta switches to the fallback where n is (anti)parallel to it (a discontinuity of the frame,
/// not of any frame-invariant quantity of a circularly symmetric cone). n_O is not validated.
Eigen::Matrix3d contact_frame(const Eigen::Vector3d& n_O);

/// The reference vector that contact_frame(n_O) uses.
const Eigen::Vector3d& contact_frame_reference(const Eigen::Vector3d& n_O);

/// dR_dn[a] = dR_OC / dn_a (3x3), treating n as an unconstrained 3-vector in the formulas of
/// contact_frame with the reference held fixed. Chain with dn/dp (tangent to the unit sphere).
std::array<Eigen::Matrix3d, 3> contact_frame_derivative(const Eigen::Vector3d& n_O);

/// Both at once (shares the intermediate terms).
void contact_frame_with_derivative(const Eigen::Vector3d& n_O, Eigen::Matrix3d& R_OC,
                                   std::array<Eigen::Matrix3d, 3>& dR_dn);

}  // namespace frogger
