#include "grasp_setting.hpp"

#include <utility>

#include "common/error.hpp"
#include "refine/trial_loop.hpp"

namespace frogger::cli {

Eigen::Isometry3d setting_object_pose(const RobotModel& robot, const ObjectModel& object) {
  if (robot.has_floating_base()) return Eigen::Isometry3d::Identity();
  return table_object_pose(object);
}

GraspSetting make_grasp_setting(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                                RefineOptions options) {
  require(robot != nullptr && object != nullptr, "make_grasp_setting: null robot or object");
  GraspSetting setting;
  setting.on_table = !robot->has_floating_base();
  options.table = setting.on_table;
  const Eigen::Isometry3d X_WO = setting_object_pose(*robot, *object);
  setting.scene = RefineScene::create(std::move(robot), std::move(object), X_WO, options);
  setting.sampler = std::make_shared<const HeuristicSampler>(make_sampler(*setting.scene));
  return setting;
}

}  // namespace frogger::cli
