#pragma once
// SimScene: a grasp scene compiled into a MuJoCo model (from write_mjcf) with the index maps
// between our robot model and MuJoCo's (coordinates → qpos / actuators, fingertips → sites).
// Owns the mjModel; episodes make their own mjData (make_data()). Not copyable.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "sim/sim_scene_spec.hpp"

namespace frogger {

struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

class SimScene {
 public:
  /// Writes the MJCF and compiles it. InputError naming the spec field, or with MuJoCo's
  /// compiler message when it rejects the scene.
  explicit SimScene(SimSceneSpec spec);
  ~SimScene();
  SimScene(const SimScene&) = delete;
  SimScene& operator=(const SimScene&) = delete;

  const SimSceneSpec& spec() const { return spec_; }
  const mjModel& model() const { return *model_; }
  mjModel& mutable_model() { return *model_; }
  const std::string& mjcf() const { return mjcf_; }

  /// Fresh data at the grasp configuration q* (servo targets = q*, motor torques 0, object at
  /// X_WO, base target at the base), kinematics computed.
  MjDataPtr make_data() const;

  /// Sets the servo joints and (floating base) the base from q with chart R_ref, and runs
  /// MuJoCo's kinematics. Carrier joints are frozen in the model: q must agree with the spec's q
  /// there (their values are ignored). InputError for a q of the wrong size.
  void set_configuration(mjData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Matrix3d& R_ref) const;

  /// World position of fingertip i's contact point after MuJoCo's kinematics.
  Eigen::Vector3d fingertip_position(const mjData& data, int fingertip) const;

  /// Pose of the palm link / of the object body in the world.
  Eigen::Isometry3d palm_pose(const mjData& data) const;
  Eigen::Isometry3d object_pose(const mjData& data) const;

  /// qpos address of coordinate c, −1 for base and carrier coordinates.
  int coordinate_qpos(int c) const { return coordinate_qpos_[static_cast<size_t>(c)]; }
  /// qvel (dof) address of coordinate c, −1 for base and carrier coordinates.
  int coordinate_dof(int c) const { return coordinate_dof_[static_cast<size_t>(c)]; }
  /// MuJoCo site of fingertip i's contact point.
  int tip_site(int fingertip) const { return tip_sites_.at(static_cast<size_t>(fingertip)); }
  int palm_body() const { return palm_body_; }
  /// Actuator of coordinate c, −1 when it has none: a position servo (servo squeeze) or a
  /// torque motor (grasp controller), see SimOptions::pickup_controller.
  int coordinate_actuator(int c) const { return coordinate_actuator_[static_cast<size_t>(c)]; }
  int object_body() const { return object_body_; }
  int base_body() const { return base_body_; }
  int base_target_mocap() const { return base_mocap_; }
  /// Bodies of the robot (every link), for gravity compensation and contact classification.
  const std::vector<int>& robot_bodies() const { return robot_bodies_; }
  bool is_robot_body(int body) const;

 private:
  SimSceneSpec spec_;
  std::string mjcf_;
  mjModel* model_ = nullptr;
  std::vector<int> coordinate_qpos_;
  std::vector<int> coordinate_dof_;
  std::vector<int> coordinate_actuator_;
  std::vector<int> tip_sites_;
  std::vector<int> robot_bodies_;
  std::vector<bool> is_robot_body_;
  int palm_body_ = -1;
  int object_body_ = -1;
  int object_qpos_ = -1;
  int base_body_ = -1;
  int base_qpos_ = -1;
  int base_mocap_ = -1;
};

}  // namespace frogger
