#pragma once
// One URDF link as the robot model stores it.

#include <string>
#include <vector>

#include "robot/collision_shape.hpp"

namespace frogger {

struct Link {
  std::string name;
  int parent_joint = -1;          ///< index into RobotModel::joints(), -1 for the root link
  std::vector<int> child_joints;  ///< in URDF document order
  std::vector<CollisionShape> collision_shapes;
  /// Non-fixed joints on the path root → this link, root first: exactly the joints whose
  /// coordinates move this link (besides the floating base).
  std::vector<int> supporting_joints;
  /// Links rigidly attached to each other through fixed joints share one body id.
  int rigid_body = -1;
};

}  // namespace frogger
