#include "sampler/palm_frame.hpp"

namespace frogger {

Eigen::Isometry3d palm_pose_in_link(const PalmFrame& palm) {
  Eigen::Isometry3d X_LP = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d n = palm.normal_L.normalized();
  // The hand spec guarantees orthogonal unit axes; re-orthogonalize only against rounding.
  const Eigen::Vector3d d = (palm.finger_direction_L - palm.finger_direction_L.dot(n) * n).normalized();
  X_LP.linear().col(0) = n;
  X_LP.linear().col(1) = d;
  X_LP.linear().col(2) = n.cross(d);
  X_LP.translation() = palm.p_LO;
  return X_LP;
}

Eigen::Isometry3d palm_pose_in_world(const RobotModel& model, const KinematicsData& data) {
  return data.X_WL(model.palm().link) * palm_pose_in_link(model.palm());
}

}  // namespace frogger
