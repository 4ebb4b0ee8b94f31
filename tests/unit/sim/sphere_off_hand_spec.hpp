#pragma once
// A scene the controller tests share: allegro_rh at mid-range joints with a 4 cm sphere 0.3 m
// away, so no fingertip touches it (the control step runs all the same).

#include <Eigen/Core>

#include "object/object_model.hpp"
#include "robot/builtin_robots.hpp"
#include "sim/object_collision.hpp"
#include "sim/sim_scene_spec.hpp"

namespace frogger::test {

inline SimSceneSpec sphere_off_hand_spec() {
  SimSceneSpec spec;
  spec.robot = load_builtin_robot("allegro_rh");
  spec.object = ObjectModel::from_primitive(Primitive::sphere(0.04));
  spec.object_geometry = object_collision_geometry(*spec.object);
  spec.q = 0.5 * (spec.robot->q_lower() + spec.robot->q_upper());
  spec.q.head<3>().setZero();
  spec.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 0.3);
  return spec;
}

}  // namespace frogger::test
