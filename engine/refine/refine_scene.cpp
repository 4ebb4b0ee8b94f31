#include "refine/refine_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "common/error.hpp"

namespace frogger {
namespace {

bool is_rigid(const Eigen::Isometry3d& X) {
  if (!X.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = X.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0;
}

}  // namespace

RefineScenePtr RefineScene::create(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                                   const Eigen::Isometry3d& X_WO, const RefineOptions& options) {
  validate_refine_options(options);
  require(robot != nullptr, "RefineScene: robot is null");
  require(object != nullptr, "RefineScene: object is null");
  require(!robot->fingertips().empty(),
          "RefineScene: robot '" + robot->name() + "' has no fingertips");
  require(is_rigid(X_WO), "RefineScene: X_WO must be a finite rigid transform");
  require(options.torque_reference != TorqueReference::kCenterOfMass ||
              object->mass_properties().center_of_mass.allFinite(),
          "RefineScene: RefineOptions.torque_reference = com, but the centre of mass of '" + object->name() +
              "' is not finite");
  if (options.table) {
    const AxisAlignedBox& box = object->bounding_box();
    double lowest_z = std::numeric_limits<double>::infinity();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p_OC((corner & 1) ? box.upper.x() : box.lower.x(),
                                 (corner & 2) ? box.upper.y() : box.lower.y(),
                                 (corner & 4) ? box.upper.z() : box.lower.z());
      lowest_z = std::min(lowest_z, (X_WO * p_OC).z());
    }
    require(lowest_z > -1e-6, "RefineScene: with RefineOptions.table the object reaches " +
                                  std::to_string(-lowest_z) +
                                  " m below the table plane z = 0 (see table_object_pose)");
  }
  RefineOptions resolved = options;  // the robot's d_pen when the options set none
  if (!resolved.fingertip_penetration) resolved.fingertip_penetration = robot->fingertip_penetration();
  return RefineScenePtr(new RefineScene(std::move(robot), std::move(object), X_WO, resolved));
}

RefineScene::RefineScene(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                         const Eigen::Isometry3d& X_WO, const RefineOptions& options)
    : robot_(std::move(robot)),
      object_(std::move(object)),
      X_WO_(X_WO),
      X_OW_(X_WO.inverse(Eigen::Isometry)),
      options_(options),
      pyramid_(options.friction_coefficient, options.pyramid_sides),
      p_OR_(options.torque_reference == TorqueReference::kCenterOfMass ? object_->mass_properties().center_of_mass
                                                                        : Eigen::Vector3d::Zero()),
      collision_scene_(std::make_shared<const CollisionScene>(robot_, object_, X_WO,
                                                              collision_settings(options, *robot_))) {}

Eigen::Isometry3d table_object_pose(const ObjectModel& object, double distance_in_front) {
  require(std::isfinite(distance_in_front),
          "table_object_pose: distance_in_front must be finite");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(distance_in_front, 0.0, -object.bounding_box().lower.z());
  return X_WO;
}

}  // namespace frogger
