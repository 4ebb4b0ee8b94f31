#pragma once
// RefineScene: the immutable half of a refinement request — robot, object, object pose, options
// and what is derived from them once (collision scene, friction pyramid). Build it once per
// request and share it (std::shared_ptr<const RefineScene>) by every RefineWorkspace of every
// thread.

#include <memory>

#include <Eigen/Geometry>

#include "collision/collision_scene.hpp"
#include "metrics/friction_pyramid.hpp"
#include "object/object_model.hpp"
#include "refine/refine_options.hpp"
#include "robot/robot_model.hpp"

namespace frogger {

class RefineScene;
using RefineScenePtr = std::shared_ptr<const RefineScene>;

class RefineScene {
 public:
  /// Validates the options (InputError naming the field), requires non-null models, a robot
  /// with at least one fingertip, a finite rigid X_WO (pose of the object O in the world W), a
  /// finite centre of mass when torques are taken about it and,
  /// with options.table, an object that does not reach below the table plane z = 0.
  static RefineScenePtr create(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                               const Eigen::Isometry3d& X_WO, const RefineOptions& options);

  const RobotModel& robot() const { return *robot_; }
  const RobotModelPtr& robot_ptr() const { return robot_; }
  const ObjectModel& object() const { return *object_; }
  const std::shared_ptr<const ObjectModel>& object_ptr() const { return object_; }
  const Eigen::Isometry3d& X_WO() const { return X_WO_; }
  const Eigen::Isometry3d& X_OW() const { return X_OW_; }
  const RefineOptions& options() const { return options_; }
  const FrictionPyramid& pyramid() const { return pyramid_; }
  /// p_OR: the point torques are taken about (RefineOptions::torque_reference), in O. Every
  /// wrench is built from the contact positions relative to it, p_i − p_OR (a constant shift:
  /// derivatives with respect to q keep their form).
  const Eigen::Vector3d& p_OR() const { return p_OR_; }
  const CollisionScenePtr& collision_scene() const { return collision_scene_; }

  int nq() const { return robot_->nq(); }
  int num_contacts() const { return static_cast<int>(robot_->fingertips().size()); }
  /// m = nc · ns, the number of primitive wrenches.
  int num_wrenches() const { return num_contacts() * pyramid_.num_sides(); }

 private:
  RefineScene(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
              const Eigen::Isometry3d& X_WO, const RefineOptions& options);

  RobotModelPtr robot_;
  std::shared_ptr<const ObjectModel> object_;
  Eigen::Isometry3d X_WO_;
  Eigen::Isometry3d X_OW_;
  RefineOptions options_;
  FrictionPyramid pyramid_;
  Eigen::Vector3d p_OR_ = Eigen::Vector3d::Zero();
  CollisionScenePtr collision_scene_;
};

/// The arm setting's object pose (method.md §9): the object rests on the table plane z = 0,
/// `distance_in_front` (m) in front of the arm base along +x, unrotated:
/// X_WO = translation(distance_in_front, 0, −z_min) with z_min the lowest point of the object's
/// bounding box in O.
Eigen::Isometry3d table_object_pose(const ObjectModel& object, double distance_in_front = 0.7);

}  // namespace frogger
