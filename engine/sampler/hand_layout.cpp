#include "sampler/hand_layout.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "robot/kinematics.hpp"
#include "robot/kinematics_data.hpp"
#include "sampler/palm_frame.hpp"

namespace frogger {

HandLayout compute_hand_layout(const RobotModel& model) {
  const auto& tips = model.fingertips();
  require(tips.size() >= 2, "heuristic sampler: robot '" + model.name() +
                                "' needs at least two fingertips (a thumb and a finger), has " +
                                std::to_string(tips.size()));
  KinematicsData data(model);  // R_ref = identity, so the base sits at the world origin
  forward_kinematics(model, data, model.nominal_q());
  const Eigen::Isometry3d X_WP = palm_pose_in_world(model, data);
  const Eigen::Isometry3d X_PW = X_WP.inverse();

  std::vector<Eigen::Vector3d> p_P(tips.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < tips.size(); ++i) {
    p_P[i] = X_PW * point_position(data, tips[i].link, tips[i].p_LC);
    sum += p_P[i];
  }
  HandLayout layout;
  double farthest = -1.0;
  const double others = static_cast<double>(tips.size() - 1);
  for (size_t i = 0; i < tips.size(); ++i) {
    const Eigen::Vector3d centroid_of_others = (sum - p_P[i]) / others;
    const double offset_d = p_P[i].y() - centroid_of_others.y();  // P's y axis is d
    if (std::abs(offset_d) > farthest) {
      farthest = std::abs(offset_d);
      layout.thumb = static_cast<int>(i);
      layout.thumb_side = offset_d >= 0.0 ? 1.0 : -1.0;
    }
  }
  for (size_t i = 0; i < tips.size(); ++i) {
    if (static_cast<int>(i) != layout.thumb) layout.fingers_by_spread.push_back(static_cast<int>(i));
  }
  std::stable_sort(layout.fingers_by_spread.begin(), layout.fingers_by_spread.end(),
                   [&](int a, int b) {
                     return p_P[static_cast<size_t>(a)].z() < p_P[static_cast<size_t>(b)].z();
                   });
  // Base at the world origin with identity rotation: X_WB = I, so X_PB = X_PW.
  layout.X_PB = X_PW;
  return layout;
}

}  // namespace frogger
