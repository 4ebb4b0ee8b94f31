#pragma once
// The squeeze that closes a grasp in simulation: every fingertip contact point is pushed
// `depth` into the object along the inward normal of its closest surface point, and the hand
// joints follow through the fingertip Jacobians (damped least squares over the servo joints,
// couplings kept, joint limits respected). A fingertip off the object is pushed toward it too
// but never moved onto it: a bad grasp stays bad.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "object/object_model.hpp"
#include "robot/robot_model.hpp"

namespace frogger {

/// Joint targets q_squeeze (nq; only servo coordinates differ from q). InputError for a q of
/// the wrong size.
Eigen::VectorXd squeeze_configuration(const RobotModel& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Matrix3d& R_ref, const ObjectModel& object,
                                      const Eigen::Isometry3d& X_WO, double depth);

/// The same with a depth per fingertip (nc entries; a negative depth moves that fingertip's
/// contact point out of the object along its outward normal). InputError for a wrong size.
Eigen::VectorXd squeeze_configuration(const RobotModel& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Matrix3d& R_ref, const ObjectModel& object,
                                      const Eigen::Isometry3d& X_WO, const Eigen::Ref<const Eigen::VectorXd>& depths);

}  // namespace frogger
