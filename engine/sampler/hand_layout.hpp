#pragma once
// Which fingertip is the thumb, how the others are ordered across the palm, and where the base
// sits relative to the palm: facts about a hand that the sampler derives once from the robot's
// nominal pre-grasp configuration (RobotModel::nominal_q()), for any hand spec.

#include <vector>

#include <Eigen/Geometry>

#include "robot/robot_model.hpp"

namespace frogger {

struct HandLayout {
  /// Index into RobotModel::fingertips() of the thumb: the fingertip farthest, along the palm's
  /// finger direction d, from the centroid of the others at nominal_q (the opposing digit: the
  /// Allegro thumb, the Barrett finger 3).
  int thumb = -1;
  /// +1 when the thumb lies on the +d side of the other fingers at nominal_q, −1 otherwise.
  double thumb_side = -1.0;
  /// The other fingertips, sorted by their nominal coordinate along the spread axis s.
  std::vector<int> fingers_by_spread;
  /// X_PB: the base (root link) frame in the palm frame at nominal_q; a floating hand's base
  /// pose for a palm target X_WP is X_WP · X_PB.
  Eigen::Isometry3d X_PB = Eigen::Isometry3d::Identity();
};

/// Derives the layout. InputError when the robot has fewer than two fingertips.
HandLayout compute_hand_layout(const RobotModel& model);

}  // namespace frogger
