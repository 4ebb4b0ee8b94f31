#include "sim/sim_scene.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <utility>

#include "common/error.hpp"
#include "robot/kinematics.hpp"
#include "robot/kinematics_data.hpp"
#include "sim/mjcf_writer.hpp"

namespace frogger {
namespace {

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the process's working directory
// (a server must not write files where it happens to run) and prints to stdout. Warnings go to
// stderr instead, once per process; MuJoCo still counts each kind per mjData (mjData::warning).
void route_mujoco_warnings_to_stderr() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = [](const char* message) {
      std::fprintf(stderr, "MuJoCo warning: %s\n", message != nullptr ? message : "");
    };
  });
}

// The model is compiled from memory through MuJoCo's virtual file system.
mjModel* compile_mjcf(const std::string& mjcf) {
  route_mujoco_warnings_to_stderr();
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: keep it off the stack
  mj_defaultVFS(vfs.get());
  const char* kName = "frogger_scene.xml";
  require(mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(mjcf.size())) == 0,
          "simulation: cannot hold the scene in MuJoCo's virtual file system");
  const int index = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());
  std::array<char, 1024> error{};
  mjModel* model = mj_loadXML(kName, vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  require(model != nullptr, std::string("simulation: MuJoCo rejected the scene: ") + error.data());
  return model;
}

int require_id(const mjModel* model, int type, const std::string& name) {
  const int id = mj_name2id(model, type, name.c_str());
  require(id >= 0, "simulation: the compiled scene has no element '" + name + "'");
  return id;
}

void set_pose(mjtNum* pos, mjtNum* quat, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  for (int i = 0; i < 3; ++i) pos[i] = p[i];
  quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
}

Eigen::Isometry3d body_pose(const mjData& data, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Map<const Eigen::Vector3d>(data.xpos + 3 * body);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data.xmat + 9 * body);
  return X;
}

}  // namespace

SimScene::SimScene(SimSceneSpec spec) : spec_(std::move(spec)) {
  mjcf_ = write_mjcf(spec_);
  model_ = compile_mjcf(mjcf_);
  const RobotModel& robot = *spec_.robot;
  try {
    coordinate_qpos_.assign(static_cast<size_t>(robot.nq()), -1);
    coordinate_dof_.assign(static_cast<size_t>(robot.nq()), -1);
    coordinate_actuator_.assign(static_cast<size_t>(robot.nq()), -1);
    const std::vector<bool> servo = servo_coordinates(robot);
    for (int c = 0; c < robot.nq(); ++c) {
      if (!servo[static_cast<size_t>(c)]) continue;
      const Joint& joint = robot.joint(robot.coordinate_joints()[static_cast<size_t>(c)]);
      const int j = require_id(model_, mjOBJ_JOINT, joint.name);
      coordinate_qpos_[static_cast<size_t>(c)] = model_->jnt_qposadr[j];
      coordinate_dof_[static_cast<size_t>(c)] = model_->jnt_dofadr[j];
      coordinate_actuator_[static_cast<size_t>(c)] = require_id(model_, mjOBJ_ACTUATOR, kSimServoPrefix + joint.name);
    }
    for (const Fingertip& tip : robot.fingertips()) {
      tip_sites_.push_back(require_id(model_, mjOBJ_SITE, kSimTipSitePrefix + tip.name));
    }
    is_robot_body_.assign(static_cast<size_t>(model_->nbody), false);
    for (const Link& link : robot.links()) {
      const int body = require_id(model_, mjOBJ_BODY, link.name);
      robot_bodies_.push_back(body);
      is_robot_body_[static_cast<size_t>(body)] = true;
    }
    palm_body_ = require_id(model_, mjOBJ_BODY, robot.link(robot.palm().link).name);
    base_body_ = require_id(model_, mjOBJ_BODY, robot.link(0).name);
    base_qpos_ = model_->jnt_qposadr[require_id(model_, mjOBJ_JOINT, "frogger_base")];
    object_body_ = require_id(model_, mjOBJ_BODY, kSimObjectBody);
    object_qpos_ = model_->jnt_qposadr[require_id(model_, mjOBJ_JOINT, "frogger_object_free")];
    base_mocap_ = model_->body_mocapid[require_id(model_, mjOBJ_BODY, kSimBaseTargetBody)];
  } catch (...) {
    mj_deleteModel(model_);
    throw;
  }
}

SimScene::~SimScene() { mj_deleteModel(model_); }

bool SimScene::is_robot_body(int body) const {
  return body >= 0 && body < static_cast<int>(is_robot_body_.size()) && is_robot_body_[static_cast<size_t>(body)];
}

MjDataPtr SimScene::make_data() const {
  MjDataPtr data(mj_makeData(model_));
  require(data != nullptr, "simulation: MuJoCo could not allocate its data");
  // qpos0 is the scene as written: robot at q*, object at X_WO, target on the base.
  set_configuration(*data, spec_.q, spec_.R_ref);
  const bool servo = spec_.options.pickup_controller == PickupController::kServoSqueeze;
  for (int c = 0; c < spec_.robot->nq(); ++c) {
    const int a = coordinate_actuator(c);
    if (a >= 0) data->ctrl[a] = servo ? spec_.q[c] : 0.0;
  }
  set_pose(data->qpos + object_qpos_, data->qpos + object_qpos_ + 3, spec_.X_WO.translation(), spec_.X_WO.linear());
  mj_forward(model_, data.get());
  return data;
}

void SimScene::set_configuration(mjData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Matrix3d& R_ref) const {
  const RobotModel& robot = *spec_.robot;
  require(q.size() == robot.nq(), "SimScene::set_configuration: q has " + std::to_string(q.size()) +
                                      " entries, robot has nq = " + std::to_string(robot.nq()));
  KinematicsData kinematics(robot);
  kinematics.R_ref = R_ref;
  forward_kinematics(robot, kinematics, q);
  // The root link (B) sits where the base is, the target on it; a fixed base is the identity.
  set_pose(data.qpos + base_qpos_, data.qpos + base_qpos_ + 3, kinematics.p_WB, kinematics.R_WB);
  set_pose(data.mocap_pos + 3 * base_mocap_, data.mocap_quat + 4 * base_mocap_, kinematics.p_WB, kinematics.R_WB);
  for (int c = 0; c < robot.nq(); ++c) {
    const int adr = coordinate_qpos(c);
    if (adr >= 0) data.qpos[adr] = q[c];
  }
  mj_kinematics(model_, &data);
}

Eigen::Vector3d SimScene::fingertip_position(const mjData& data, int fingertip) const {
  const int site = tip_sites_.at(static_cast<size_t>(fingertip));
  return Eigen::Map<const Eigen::Vector3d>(data.site_xpos + 3 * site);
}

Eigen::Isometry3d SimScene::palm_pose(const mjData& data) const { return body_pose(data, palm_body_); }

Eigen::Isometry3d SimScene::object_pose(const mjData& data) const { return body_pose(data, object_body_); }

}  // namespace frogger
