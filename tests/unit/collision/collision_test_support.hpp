#pragma once
// Shared helpers of the collision tests: small robots built in memory around a given collision
// geometry, configurations near an object, central differences.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "collision/collision_evaluator.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "object/object_model.hpp"

namespace frogger::test {

inline MeshResolver no_meshes() {
  return [](const std::string& name) -> std::string {
    throw std::runtime_error("test robots have no meshes: " + name);
  };
}

inline std::string hand_spec(const std::string& fingertip_link) {
  return R"({"name": "test", "base": "floating",
    "fingertips": [{"name": "tip", "link": ")" + fingertip_link +
         R"(", "contact_point": [0, 0, 0], "radius": 0.01}],
    "palm": {"link": "a", "origin": [0, 0, 0], "normal": [1, 0, 0], "finger_direction": [0, 0, 1]}})";
}

/// One floating link "a" carrying `collision_xml` (URDF <collision> elements). q = base only.
inline RobotModelPtr single_link_robot(const std::string& collision_xml) {
  const std::string urdf = R"(<?xml version="1.0"?><robot name="single"><link name="a">)" +
                           collision_xml + "</link></robot>";
  return RobotModel::from_strings(urdf, hand_spec("a"), no_meshes(), "single.urdf");
}

/// Floating link "a" (geometry `a_xml`), a prismatic joint "slide" along x to a bare link "m",
/// a revolute joint "turn" about z to link "b" (geometry `b_xml`). "a" and "b" are not joined
/// directly, so (a, b) is a self-collision candidate. q = [base(6), slide, turn]; "b" is the
/// fingertip link.
inline RobotModelPtr two_link_robot(const std::string& a_xml, const std::string& b_xml) {
  const std::string urdf = R"(<?xml version="1.0"?><robot name="two">
    <link name="a">)" + a_xml + R"(</link>
    <joint name="slide" type="prismatic"><parent link="a"/><child link="m"/>
      <axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <link name="m"/>
    <joint name="turn" type="revolute"><parent link="m"/><child link="b"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <link name="b">)" + b_xml + R"(</link></robot>)";
  return RobotModel::from_strings(urdf, hand_spec("b"), no_meshes(), "two.urdf");
}

inline std::string sphere_xml(double radius, const std::string& xyz = "0 0 0") {
  return R"(<collision><origin xyz=")" + xyz + R"(" rpy="0 0 0"/><geometry><sphere radius=")" +
         std::to_string(radius) + R"("/></geometry></collision>)";
}
inline std::string box_xml(double side, const std::string& rpy = "0 0 0") {
  const std::string s = std::to_string(side);
  return R"(<collision><origin xyz="0 0 0" rpy=")" + rpy + R"("/><geometry><box size=")" + s +
         " " + s + " " + s + R"("/></geometry></collision>)";
}
/// The project's capsule convention: a <cylinder> whose collision name starts with "capsule".
inline std::string capsule_xml(double radius, double length, const std::string& rpy = "0 0 0") {
  return R"(<collision name="capsule_test"><origin xyz="0 0 0" rpy=")" + rpy +
         R"("/><geometry><cylinder radius=")" + std::to_string(radius) + R"(" length=")" +
         std::to_string(length) + R"("/></geometry></collision>)";
}

/// g(q) through forward kinematics.
inline Eigen::VectorXd constraint_values(CollisionEvaluator& evaluator, KinematicsData& kin,
                                         const Eigen::VectorXd& q, Eigen::MatrixXd* dg_dq = nullptr) {
  forward_kinematics(evaluator.scene().robot(), kin, q);
  Eigen::VectorXd g(evaluator.num_constraints());
  evaluator.evaluate(kin, g, dg_dq);
  return g;
}

}  // namespace frogger::test

namespace frogger::test {

/// A configuration of `robot` (floating base) whose fingertip `tip` sits `offset` (m) outside
/// the object's surface near direction `direction` (object at the world origin), with the
/// joints drawn around the nominal ones.
inline Eigen::VectorXd configuration_near_object(const RobotModel& robot, const ObjectModel& object,
                                                 KinematicsData& kin, std::mt19937& rng, int tip,
                                                 double offset) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd q = robot.nominal_q();
  for (int i = robot.num_base_coordinates(); i < robot.nq(); ++i) {
    q[i] = std::clamp(q[i] + 0.3 * unit(rng), robot.q_lower()[i], robot.q_upper()[i]);
  }
  for (int i = 3; i < 6; ++i) q[i] = std::numbers::pi * unit(rng);
  q.head<3>().setZero();
  forward_kinematics(robot, kin, q);
  const Fingertip& f = robot.fingertips()[static_cast<size_t>(tip)];
  const Eigen::Vector3d p_tip = point_position(kin, f.link, f.p_LC);
  // Project a point on a random ray onto the surface, then step out along the normal.
  Eigen::Vector3d p(unit(rng), unit(rng), unit(rng));
  p = 0.1 * p.normalized();
  SdfResult sdf;
  for (int iteration = 0; iteration < 3; ++iteration) {
    object.query(p, SdfQueryOptions{HessianMethod::kNone, nullptr}, sdf);
    p -= sdf.distance * sdf.gradient;
  }
  q.head<3>() = p + offset * sdf.gradient - p_tip;
  return q;
}

}  // namespace frogger::test
