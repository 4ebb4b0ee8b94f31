#include "sim/mjcf_writer.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <utility>

#include "common/error.hpp"
#include "robot/kinematics.hpp"
#include "robot/kinematics_data.hpp"

namespace frogger {
namespace {

// Collision classes (MuJoCo collides a pair when contype of one & conaffinity of the other):
// robot–robot and robot–object yes, object–table when SimOptions::object_table_contact,
// robot–table no.
constexpr int kRobotType = 1, kRobotAffinity = 1;
constexpr int kObjectType = 2, kObjectAffinity = 1;
constexpr int kTableType = 4, kTableAffinity = 2;

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// Full double precision: the scene must reproduce our kinematics to 1e-6 m and better.
std::string numbers(std::initializer_list<double> values) {
  std::ostringstream out;
  out << std::setprecision(17);
  bool first = true;
  for (double v : values) {
    out << (first ? "" : " ") << v;
    first = false;
  }
  return out.str();
}

std::string pose_attributes(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Eigen::Quaterniond quaternion(R);
  quaternion.normalize();
  return "pos=\"" + numbers({p.x(), p.y(), p.z()}) + "\" quat=\"" +
         numbers({quaternion.w(), quaternion.x(), quaternion.y(), quaternion.z()}) + "\"";
}

std::string vertex_list(const std::vector<Eigen::Vector3d>& vertices) {
  std::ostringstream out;
  out << std::setprecision(17);
  for (size_t i = 0; i < vertices.size(); ++i) {
    out << (i == 0 ? "" : " ") << vertices[i].x() << " " << vertices[i].y() << " " << vertices[i].z();
  }
  return out.str();
}

// The child's pose in its parent at q for a frozen joint, at 0 for a moving one (MuJoCo then
// adds the joint motion in the child frame, as our kinematics does).
Eigen::Isometry3d child_pose(const Joint& joint, double q) {
  Eigen::Isometry3d X_PC = joint.X_PJ;
  if (joint.is_rotational()) {
    X_PC.linear() = joint.X_PJ.linear() * Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
  } else if (joint.type == JointType::kPrismatic) {
    X_PC.translation() += q * joint.axis_P;
  }
  return X_PC;
}

class MjcfBuilder {
 public:
  explicit MjcfBuilder(const SimSceneSpec& spec)
      : spec_(spec), robot_(*spec.robot), carrier_(carrier_joints(robot_)) {}

  std::string build() {
    const SimOptions& o = spec_.options;
    xml_ << std::setprecision(17);
    xml_ << "<mujoco model=\"" << escape("frogger grasp: " + robot_.name()) << "\">\n";
    // Meshes are given inline; inertias of links from their geoms, of the object explicitly.
    xml_ << "  <compiler angle=\"radian\" inertiafromgeom=\"auto\" boundmass=\"1e-4\" boundinertia=\"1e-9\"/>\n";
    // Elliptic cones with a high impedance ratio: MuJoCo's recommended setting against
    // creeping slip in grasps (friction constraints as stiff as the normal ones).
    xml_ << "  <option timestep=\"" << o.timestep_s << "\" gravity=\"0 0 0\" integrator=\"Euler\" cone=\""
         << (o.elliptic_cones ? "elliptic" : "pyramidal") << "\" impratio=\"" << o.impratio << "\"/>\n";
    xml_ << "  <size njmax=\"2000\" nconmax=\"500\"/>\n";
    xml_ << "  <visual><global offwidth=\"" << spec_.offscreen_width << "\" offheight=\"" << spec_.offscreen_height
         << "\"/><quality shadowsize=\"2048\"/></visual>\n";
    // Friction and contact stiffness of every geom (both sides of a contact have the same).
    const std::string surface = "friction=\"" + numbers({o.friction_coefficient, o.torsional_friction_m, 0.0001}) +
                                "\" solref=\"" + numbers({o.contact_time_constant_s, 1.0}) + "\"";
    xml_ << "  <default>\n"
         << "    <default class=\"robot\"><geom contype=\"" << kRobotType << "\" conaffinity=\"" << kRobotAffinity
         << "\" condim=\"" << o.contact_dimension << "\" " << surface << " density=\"" << o.link_density
         << "\" rgba=\"0.55 0.6 0.7 1\"/>\n"
         << "      <joint damping=\"" << o.joint_damping << "\" armature=\"" << o.joint_armature
         << "\" limited=\"true\"/></default>\n"
         << "    <default class=\"object\"><geom contype=\"" << kObjectType << "\" conaffinity=\"" << kObjectAffinity
         << "\" condim=\"" << o.contact_dimension << "\" " << surface
         << " rgba=\"0.95 0.55 0.2 1\"/></default>\n"
         << "  </default>\n";
    write_assets();
    xml_ << "  <worldbody>\n";
    xml_ << "    <light directional=\"true\" pos=\"0 0 3\" dir=\"0 0 -1\" diffuse=\"0.6 0.6 0.6\"/>\n";
    if (spec_.table) {
      xml_ << "    <geom name=\"" << kSimTableGeom << "\" type=\"plane\" size=\"2 2 0.1\" contype=\"" << kTableType
           << "\" conaffinity=\"" << (o.object_table_contact ? kTableAffinity : 0) << "\" condim=\"3\" " << surface
           << " rgba=\"0.8 0.8 0.8 1\"/>\n";
    }
    write_robot();
    write_object();
    xml_ << "  </worldbody>\n";
    write_contact_exclusions();
    xml_ << "  <equality><weld body1=\"" << kSimBaseTargetBody << "\" body2=\"" << escape(robot_.link(0).name)
         << "\" solref=\"" << o.base_weld_time_constant_s << " 1\"/></equality>\n";
    write_actuators();
    xml_ << "</mujoco>\n";
    return xml_.str();
  }

 private:
  void write_assets() {
    xml_ << "  <asset>\n";
    // A light backdrop for pictures (MuJoCo's default background is black).
    xml_ << "    <texture type=\"skybox\" builtin=\"gradient\" rgb1=\"1 1 1\" rgb2=\"0.75 0.8 0.88\" width=\"32\" "
            "height=\"32\"/>\n";
    for (size_t l = 0; l < robot_.links().size(); ++l) {
      const Link& link = robot_.links()[l];
      for (size_t s = 0; s < link.collision_shapes.size(); ++s) {
        const CollisionShape& shape = link.collision_shapes[s];
        if (shape.type != ShapeType::kConvexMesh || !shape.hull_vertices) continue;
        xml_ << "    <mesh name=\"" << mesh_name(l, s) << "\" vertex=\"" << vertex_list(*shape.hull_vertices) << "\"/>\n";
      }
    }
    for (size_t k = 0; k < spec_.object_geometry.pieces.size(); ++k) {
      xml_ << "    <mesh name=\"object_piece_" << k << "\" vertex=\"" << vertex_list(spec_.object_geometry.pieces[k])
           << "\"/>\n";
    }
    xml_ << "  </asset>\n";
  }

  static std::string mesh_name(size_t link, size_t shape) {
    return "link" + std::to_string(link) + "_shape" + std::to_string(shape);
  }

  void write_robot() {
    KinematicsData kinematics(robot_);
    kinematics.R_ref = spec_.R_ref;
    forward_kinematics(robot_, kinematics, spec_.q);
    // The kinematic target starts where the base is; the weld holds that relative pose.
    const std::string root_pose = pose_attributes(kinematics.p_WB, kinematics.R_WB);
    xml_ << "    <body name=\"" << kSimBaseTargetBody << "\" mocap=\"true\" " << root_pose << "/>\n";
    write_link(0, root_pose, "      ", true);
  }

  void write_link(int link_index, const std::string& pose, const std::string& indent, bool root) {
    const Link& link = robot_.link(link_index);
    const std::string outer = indent.substr(2);
    xml_ << outer << "<body name=\"" << escape(link.name) << "\" childclass=\"robot\" " << pose << ">\n";
    if (root) {
      xml_ << indent << "<freejoint name=\"frogger_base\"/>\n";
    } else {
      const Joint& joint = robot_.joint(link.parent_joint);
      const bool frozen = std::find(carrier_.begin(), carrier_.end(), link.parent_joint) != carrier_.end();
      if (joint.type != JointType::kFixed && !frozen) {
        xml_ << indent << "<joint name=\"" << escape(joint.name) << "\" type=\""
             << (joint.is_rotational() ? "hinge" : "slide") << "\" pos=\"0 0 0\" axis=\""
             << numbers({joint.axis.x(), joint.axis.y(), joint.axis.z()}) << "\" range=\""
             << numbers({joint.lower, joint.upper}) << "\"/>\n";
      }
    }
    if (link.collision_shapes.empty()) {
      // No geometry, so no mass from geoms: a small placeholder keeps MuJoCo's checks happy.
      xml_ << indent << "<inertial pos=\"0 0 0\" mass=\"0.001\" diaginertia=\"1e-7 1e-7 1e-7\"/>\n";
    }
    for (size_t s = 0; s < link.collision_shapes.size(); ++s) write_link_geom(link, static_cast<size_t>(link_index), s, indent);
    for (size_t f = 0; f < robot_.fingertips().size(); ++f) {
      const Fingertip& tip = robot_.fingertips()[f];
      if (tip.link != link_index) continue;
      xml_ << indent << "<site name=\"" << kSimTipSitePrefix << escape(tip.name) << "\" pos=\""
           << numbers({tip.p_LC.x(), tip.p_LC.y(), tip.p_LC.z()}) << "\" size=\"0.003\" rgba=\"1 0 0 1\"/>\n";
    }
    for (int child_joint : link.child_joints) {
      const Joint& joint = robot_.joint(child_joint);
      const double q = joint.q_index >= 0 ? spec_.q[joint.q_index] : 0.0;
      const bool frozen = std::find(carrier_.begin(), carrier_.end(), child_joint) != carrier_.end();
      const Eigen::Isometry3d X_PC = child_pose(joint, frozen ? q : 0.0);
      write_link(joint.child_link, pose_attributes(X_PC.translation(), X_PC.linear()), indent + "  ", false);
    }
    xml_ << outer << "</body>\n";
  }

  void write_link_geom(const Link& link, size_t link_index, size_t s, const std::string& indent) {
    const CollisionShape& shape = link.collision_shapes[s];
    const std::string pose = pose_attributes(shape.X_LG.translation(), shape.X_LG.linear());
    xml_ << indent << "<geom ";
    switch (shape.type) {
      case ShapeType::kBox: {
        const Eigen::Vector3d half = shape.box_size / 2.0;
        xml_ << "type=\"box\" size=\"" << numbers({half.x(), half.y(), half.z()}) << "\"";
        break;
      }
      case ShapeType::kSphere: xml_ << "type=\"sphere\" size=\"" << shape.radius << "\""; break;
      case ShapeType::kCylinder:
        xml_ << "type=\"cylinder\" size=\"" << numbers({shape.radius, shape.length / 2.0}) << "\"";
        break;
      case ShapeType::kCapsule:
        xml_ << "type=\"capsule\" size=\"" << numbers({shape.radius, shape.length / 2.0}) << "\"";
        break;
      case ShapeType::kConvexMesh: xml_ << "type=\"mesh\" mesh=\"" << mesh_name(link_index, s) << "\""; break;
    }
    xml_ << " " << pose << "/>\n";
  }

  void write_object() {
    const ObjectModel& object = *spec_.object;
    const MassProperties& mp = object.mass_properties();
    double mass = 0.0;
    Eigen::Matrix3d I;
    Eigen::Vector3d com = mp.center_of_mass;
    if (spec_.object_inertial) {
      mass = spec_.object_inertial->mass;
      I = spec_.object_inertial->I_Cm;
      com = spec_.object_inertial->p_OCm;
    } else {
      const double volume = std::abs(mp.volume);
      require(volume > 0.0 && std::isfinite(volume), "SimSceneSpec.object: '" + object.name() + "' has no volume");
      mass = volume * spec_.options.object_density;
      // The inertia scales with the mass at fixed shape.
      I = mp.mass > 0.0 ? Eigen::Matrix3d(mp.inertia * (mass / mp.mass))
                        : Eigen::Matrix3d(Eigen::Matrix3d::Identity() * mass * 1e-4);
    }
    xml_ << "    <body name=\"" << kSimObjectBody << "\" childclass=\"object\" "
         << pose_attributes(spec_.X_WO.translation(), spec_.X_WO.linear()) << ">\n"
         << "      <freejoint name=\"frogger_object_free\"/>\n"
         << "      <inertial pos=\"" << numbers({com.x(), com.y(), com.z()})
         << "\" mass=\"" << mass << "\" fullinertia=\""
         << numbers({I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}) << "\"/>\n";
    if (const Primitive* p = object.primitive()) {
      xml_ << "      <geom ";
      switch (p->shape) {
        case PrimitiveShape::kSphere: xml_ << "type=\"sphere\" size=\"" << p->radius << "\""; break;
        case PrimitiveShape::kBox:
          xml_ << "type=\"box\" size=\"" << numbers({p->size.x() / 2, p->size.y() / 2, p->size.z() / 2}) << "\"";
          break;
        case PrimitiveShape::kCylinder:
          xml_ << "type=\"cylinder\" size=\"" << numbers({p->radius, p->length / 2}) << "\"";
          break;
        case PrimitiveShape::kCapsule:
          xml_ << "type=\"capsule\" size=\"" << numbers({p->radius, p->length / 2}) << "\"";
          break;
        case PrimitiveShape::kEllipsoid:
          xml_ << "type=\"ellipsoid\" size=\"" << numbers({p->semi_axes.x(), p->semi_axes.y(), p->semi_axes.z()})
               << "\"";
          break;
      }
      xml_ << "/>\n";
    }
    for (size_t k = 0; k < spec_.object_geometry.pieces.size(); ++k) {
      xml_ << "      <geom type=\"mesh\" mesh=\"object_piece_" << k << "\"/>\n";
    }
    xml_ << "    </body>\n";
  }

  // Pairs our collision model does not check (same rigid body, joined by a joint, the hand
  // spec's ignore list) must not touch in MuJoCo either: some overlap by design.
  void write_contact_exclusions() {
    std::set<std::pair<int, int>> checked(robot_.collision_pairs().begin(), robot_.collision_pairs().end());
    std::vector<int> with_geometry;
    for (size_t l = 0; l < robot_.links().size(); ++l) {
      if (!robot_.links()[l].collision_shapes.empty()) with_geometry.push_back(static_cast<int>(l));
    }
    xml_ << "  <contact>\n";
    for (size_t a = 0; a < with_geometry.size(); ++a) {
      for (size_t b = a + 1; b < with_geometry.size(); ++b) {
        const int i = with_geometry[a], j = with_geometry[b];
        if (checked.count({i, j}) != 0 || checked.count({j, i}) != 0) continue;
        xml_ << "    <exclude body1=\"" << escape(robot_.link(i).name) << "\" body2=\"" << escape(robot_.link(j).name)
             << "\"/>\n";
      }
    }
    xml_ << "  </contact>\n";
  }

  void write_actuators() {
    const std::vector<bool> servo = servo_coordinates(robot_);
    const SimOptions& o = spec_.options;
    xml_ << "  <actuator>\n";
    for (int c = 0; c < robot_.nq(); ++c) {
      if (!servo[static_cast<size_t>(c)]) continue;
      const Joint& joint = robot_.joint(robot_.coordinate_joints()[static_cast<size_t>(c)]);
      if (o.pickup_controller == PickupController::kGraspController) {
        // A torque motor: the grasp controller computes the torque every step.
        xml_ << "    <motor name=\"" << kSimServoPrefix << escape(joint.name) << "\" joint=\"" << escape(joint.name)
             << "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\""
             << numbers({-o.joint_torque_limit, o.joint_torque_limit}) << "\"/>\n";
        continue;
      }
      xml_ << "    <position name=\"" << kSimServoPrefix << escape(joint.name) << "\" joint=\"" << escape(joint.name)
           << "\" kp=\"" << o.joint_stiffness << "\" ctrllimited=\"true\" ctrlrange=\""
           << numbers({joint.lower, joint.upper}) << "\" forcelimited=\"true\" forcerange=\""
           << numbers({-o.joint_torque_limit, o.joint_torque_limit}) << "\"/>\n";
    }
    xml_ << "  </actuator>\n";
  }

  const SimSceneSpec& spec_;
  const RobotModel& robot_;
  const std::vector<int> carrier_;
  std::ostringstream xml_;
};

}  // namespace

std::string write_mjcf(const SimSceneSpec& spec) {
  validate_sim_scene_spec(spec);
  return MjcfBuilder(spec).build();
}

}  // namespace frogger
