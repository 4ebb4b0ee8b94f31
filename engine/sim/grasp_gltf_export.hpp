#pragma once
// A grasp as a glTF 2.0 scene for any 3-D viewer: every robot collision shape at q (in the
// world frame), the object mesh at X_WO, and small spheres at the contact points. Written by
// assimp's exporter: binary .glb or text .gltf by the file's extension.

#include <filesystem>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "object/object_model.hpp"
#include "robot/robot_model.hpp"

namespace frogger {

/// `contact_points_W` (3 × n) may be empty. InputError for a q of the wrong size, an extension
/// other than .glb / .gltf, or a failed write (naming the path).
void export_grasp_gltf(const RobotModel& robot, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Matrix3d& R_ref,
                       const ObjectModel& object, const Eigen::Isometry3d& X_WO, const Eigen::Matrix3Xd& contact_points_W,
                       const std::filesystem::path& path);

}  // namespace frogger
