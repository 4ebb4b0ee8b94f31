#include "sim/sim_scene_spec.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "common/error.hpp"

namespace frogger {

std::vector<int> carrier_joints(const RobotModel& robot) {
  return robot.link(robot.palm().link).supporting_joints;
}

std::vector<bool> servo_coordinates(const RobotModel& robot) {
  std::vector<bool> servo(static_cast<size_t>(robot.nq()), false);
  const std::vector<int> carrier = carrier_joints(robot);
  for (int c = robot.num_base_coordinates(); c < robot.nq(); ++c) {
    const int joint = robot.coordinate_joints()[static_cast<size_t>(c)];
    servo[static_cast<size_t>(c)] = std::find(carrier.begin(), carrier.end(), joint) == carrier.end();
  }
  return servo;
}

void validate_sim_scene_spec(const SimSceneSpec& spec) {
  require(spec.robot != nullptr, "SimSceneSpec.robot: missing");
  require(spec.object != nullptr, "SimSceneSpec.object: missing");
  require(spec.q.size() == spec.robot->nq(),
          "SimSceneSpec.q: has " + std::to_string(spec.q.size()) + " entries, robot '" + spec.robot->name() +
              "' has nq = " + std::to_string(spec.robot->nq()));
  require(spec.q.allFinite(), "SimSceneSpec.q: non-finite entry");
  require(spec.R_ref.allFinite() &&
              (spec.R_ref.transpose() * spec.R_ref - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
              spec.R_ref.determinant() > 0.0,
          "SimSceneSpec.R_ref: not a rotation matrix");
  require(spec.X_WO.matrix().allFinite() &&
              (spec.X_WO.linear().transpose() * spec.X_WO.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-6,
          "SimSceneSpec.X_WO: not a rigid transform");
  const bool primitive = spec.object->primitive() != nullptr;
  require(primitive == (spec.object_geometry.kind == ObjectCollisionKind::kPrimitive),
          "SimSceneSpec.object_geometry: kind '" + std::string(to_string(spec.object_geometry.kind)) +
              "' does not match the object (" + (primitive ? "a primitive" : "a mesh") + ")");
  require(primitive || !spec.object_geometry.pieces.empty(), "SimSceneSpec.object_geometry: no convex piece");
  for (const auto& piece : spec.object_geometry.pieces) {
    require(piece.size() >= 4, "SimSceneSpec.object_geometry: a convex piece has fewer than 4 vertices");
  }
  if (spec.object_inertial) {
    const ObjectInertial& in = *spec.object_inertial;
    require(std::isfinite(in.mass) && in.mass > 0.0, "SimSceneSpec.object_inertial.mass: must be finite and > 0");
    require(in.p_OCm.allFinite(), "SimSceneSpec.object_inertial.p_OCm: non-finite entry");
    require(in.I_Cm.allFinite() && (in.I_Cm - in.I_Cm.transpose()).norm() <= 1e-12 * (1.0 + in.I_Cm.norm()),
            "SimSceneSpec.object_inertial.I_Cm: not a finite symmetric matrix");
    const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(in.I_Cm).eigenvalues();
    const double slack = 1e-9 * principal.maxCoeff();
    require(principal.minCoeff() > 0.0 && principal[0] + principal[1] + slack >= principal[2],
            "SimSceneSpec.object_inertial.I_Cm: not positive definite or violates the triangle inequality");
  }
  require(spec.offscreen_width >= 16 && spec.offscreen_width <= 8192 && spec.offscreen_height >= 16 &&
              spec.offscreen_height <= 8192,
          "SimSceneSpec.offscreen_width/height: must be in [16, 8192] pixels");
  validate_sim_options(spec.options);
}

}  // namespace frogger
