#include "robot/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <urdf_parser/urdf_parser.h>

#include "common/error.hpp"
#include "robot/convex_hull.hpp"
#include "robot/so3.hpp"
#include "robot/urdf_validation.hpp"

namespace frogger {

const char* to_string(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "?";
}

const char* to_string(ShapeType type) {
  switch (type) {
    case ShapeType::kBox: return "box";
    case ShapeType::kSphere: return "sphere";
    case ShapeType::kCylinder: return "cylinder";
    case ShapeType::kCapsule: return "capsule";
    case ShapeType::kConvexMesh: return "convex_mesh";
  }
  return "?";
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kContinuousJointBound = 2.0 * std::numbers::pi;

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const urdf::Rotation& r = pose.rotation;
  X.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

std::string read_file(const std::filesystem::path& path, const std::string& what) {
  std::ifstream stream(path, std::ios::binary);
  require(stream.good() && !std::filesystem::is_directory(path),
          "cannot read " + what + " '" + path.string() + "'");
  std::ostringstream bytes;
  bytes << stream.rdbuf();
  return bytes.str();
}

}  // namespace

// Assembles a RobotModel from the checked URDF and hand spec. A class (not free functions) so
// it can be the model's only friend.
class RobotModelBuilder {
 public:
  RobotModelBuilder(const std::string& urdf_source, const std::string& spec_source,
                    const MeshResolver& mesh_resolver)
      : urdf_source_(urdf_source), spec_source_(spec_source), mesh_resolver_(mesh_resolver) {}

  RobotModelPtr build(const std::string& urdf_text, const std::string& spec_text) {
    const UrdfDocumentFacts facts = check_urdf_document(urdf_text, urdf_source_);
    const HandSpec spec = parse_hand_spec(spec_text, spec_source_);
    const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_text);
    require(urdf_model != nullptr && urdf_model->getRoot() != nullptr,
            urdf_source_ + ": urdfdom could not parse the URDF (its console log has details)");
    for (size_t i = 0; i < facts.joint_names_in_document_order.size(); ++i) {
      document_rank_[facts.joint_names_in_document_order[i]] = i;
    }

    model_.name_ = spec.name;
    model_.base_type_ = spec.base;
    model_.fingertip_penetration_ = spec.fingertip_penetration;
    add_link_subtree(*urdf_model->getRoot(), -1);
    assign_coordinates();
    assign_rigid_bodies();
    add_fingertips_and_palm(spec);
    add_couplings();
    add_nominal_configuration(spec);
    add_collision_pairs(spec);
    add_warnings();
    return std::make_shared<const RobotModel>(std::move(model_));
  }

 private:
  std::string spec_where(const std::string& field) const {
    return spec_source_ + ": hand spec " + field + ": ";
  }

  // Depth-first: the link, then each child joint (document order) followed by its subtree.
  void add_link_subtree(const urdf::Link& urdf_link, int parent_joint) {
    const int link_index = static_cast<int>(model_.links_.size());
    Link link;
    link.name = urdf_link.name;
    link.parent_joint = parent_joint;
    for (const urdf::CollisionSharedPtr& collision : urdf_link.collision_array) {
      if (collision && collision->geometry) {
        link.collision_shapes.push_back(make_shape(*collision, urdf_link.name));
      }
    }
    if (parent_joint >= 0) {
      const Joint& joint = model_.joints_[static_cast<size_t>(parent_joint)];
      link.supporting_joints = model_.links_[static_cast<size_t>(joint.parent_link)].supporting_joints;
      if (joint.is_actuated_coordinate()) link.supporting_joints.push_back(parent_joint);
    }
    model_.links_.push_back(std::move(link));
    model_.link_names_[urdf_link.name] = link_index;

    std::vector<urdf::JointSharedPtr> children = urdf_link.child_joints;
    std::sort(children.begin(), children.end(), [this](const auto& a, const auto& b) {
      return document_rank_.at(a->name) < document_rank_.at(b->name);
    });
    const std::vector<urdf::LinkSharedPtr>& child_links = urdf_link.child_links;
    for (const urdf::JointSharedPtr& urdf_joint : children) {
      const auto child = std::find_if(child_links.begin(), child_links.end(), [&](const auto& l) {
        return l->name == urdf_joint->child_link_name;
      });
      require(child != child_links.end(),
              urdf_source_ + ": joint '" + urdf_joint->name + "': child link missing");
      const int joint_index = static_cast<int>(model_.joints_.size());
      model_.joints_.push_back(make_joint(*urdf_joint, link_index));
      model_.joint_names_[urdf_joint->name] = joint_index;
      model_.links_[static_cast<size_t>(link_index)].child_joints.push_back(joint_index);
      model_.joints_.back().child_link = static_cast<int>(model_.links_.size());
      add_link_subtree(**child, joint_index);
    }
  }

  Joint make_joint(const urdf::Joint& urdf_joint, int parent_link) {
    const std::string what = urdf_source_ + ": joint '" + urdf_joint.name + "': ";
    Joint joint;
    joint.name = urdf_joint.name;
    joint.parent_link = parent_link;
    switch (urdf_joint.type) {
      case urdf::Joint::REVOLUTE: joint.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: joint.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: joint.type = JointType::kFixed; break;
      default: throw InputError(what + "unsupported joint type");
    }
    joint.X_PJ = to_isometry(urdf_joint.parent_to_joint_origin_transform);
    const Eigen::Vector3d axis(urdf_joint.axis.x, urdf_joint.axis.y, urdf_joint.axis.z);
    if (joint.type != JointType::kFixed) {
      require(axis.allFinite() && axis.norm() > 1e-9, what + "axis is zero or not finite");
      joint.axis = axis.normalized();
    }
    require(joint.X_PJ.matrix().allFinite(), what + "origin is not finite");
    if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
      require(urdf_joint.limits != nullptr, what + "missing <limit>");
      joint.lower = urdf_joint.limits->lower;
      joint.upper = urdf_joint.limits->upper;
      require(std::isfinite(joint.lower) && std::isfinite(joint.upper) && joint.lower <= joint.upper,
              what + "limits must be finite with lower <= upper");
    } else if (joint.type == JointType::kContinuous) {
      joint.lower = -kContinuousJointBound;
      joint.upper = kContinuousJointBound;
    }
    if (urdf_joint.limits != nullptr) joint.velocity_limit = urdf_joint.limits->velocity;
    if (urdf_joint.mimic != nullptr) {
      JointMimic mimic;
      mimic.multiplier = urdf_joint.mimic->multiplier;
      mimic.offset = urdf_joint.mimic->offset;
      joint.mimic = mimic;
      mimic_leader_names_[urdf_joint.name] = urdf_joint.mimic->joint_name;
    }
    joint.R_PJ = joint.X_PJ.linear();
    const Eigen::Matrix3d K = skew(joint.axis);
    joint.R_PJ_K = joint.R_PJ * K;
    joint.R_PJ_K2 = joint.R_PJ * K * K;
    joint.axis_P = joint.R_PJ * joint.axis;
    return joint;
  }

  CollisionShape make_shape(const urdf::Collision& collision, const std::string& link_name) const {
    const std::string what = urdf_source_ + ": link '" + link_name + "' <collision" +
                             (collision.name.empty() ? "" : " name='" + collision.name + "'") +
                             ">: ";
    CollisionShape shape;
    shape.name = collision.name;
    shape.X_LG = to_isometry(collision.origin);
    const urdf::Geometry& geometry = *collision.geometry;
    switch (geometry.type) {
      case urdf::Geometry::SPHERE: {
        shape.type = ShapeType::kSphere;
        shape.radius = static_cast<const urdf::Sphere&>(geometry).radius;
        shape.geometry = std::make_shared<fcl::Sphered>(shape.radius);
        break;
      }
      case urdf::Geometry::BOX: {
        shape.type = ShapeType::kBox;
        const urdf::Vector3& size = static_cast<const urdf::Box&>(geometry).dim;
        shape.box_size = Eigen::Vector3d(size.x, size.y, size.z);
        shape.geometry = std::make_shared<fcl::Boxd>(size.x, size.y, size.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
        shape.radius = cylinder.radius;
        shape.length = cylinder.length;
        // URDF has no capsule; the project's convention marks one by the collision's name.
        if (collision.name.rfind("capsule", 0) == 0) {
          shape.type = ShapeType::kCapsule;
          shape.geometry = std::make_shared<fcl::Capsuled>(shape.radius, shape.length);
        } else {
          shape.type = ShapeType::kCylinder;
          shape.geometry = std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
        }
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
        shape.type = ShapeType::kConvexMesh;
        shape.mesh_filename = mesh.filename;
        require(static_cast<bool>(mesh_resolver_),
                what + "mesh '" + mesh.filename + "' but no mesh resolver was given");
        ConvexHull hull;
        try {
          hull = convex_hull_of_mesh(mesh_resolver_(mesh.filename), mesh.filename,
                                     Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z));
        } catch (const InputError& e) {
          throw InputError(what + e.what());
        }
        auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(std::move(hull.vertices));
        auto triangles = std::make_shared<std::vector<Eigen::Vector3i>>(std::move(hull.triangles));
        auto faces = std::make_shared<std::vector<int>>();
        faces->reserve(triangles->size() * 4);
        for (const Eigen::Vector3i& t : *triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
        shape.geometry =
            std::make_shared<fcl::Convexd>(vertices, static_cast<int>(triangles->size()), faces);
        shape.hull_vertices = vertices;
        shape.hull_triangles = triangles;
        break;
      }
      default:
        throw InputError(what + "unsupported geometry type");
    }
    shape.geometry->computeLocalAABB();
    return shape;
  }

  void assign_coordinates() {
    RobotModel& m = model_;
    if (m.has_floating_base()) {
      m.coordinate_names_ = {"base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz"};
      m.coordinate_joints_.assign(6, -1);
    }
    for (size_t j = 0; j < m.joints_.size(); ++j) {
      Joint& joint = m.joints_[j];
      if (!joint.is_actuated_coordinate()) continue;
      joint.q_index = static_cast<int>(m.coordinate_names_.size());
      m.coordinate_names_.push_back(joint.name);
      m.coordinate_joints_.push_back(static_cast<int>(j));
    }
    m.nq_ = static_cast<int>(m.coordinate_names_.size());
    m.q_lower_.resize(m.nq_);
    m.q_upper_.resize(m.nq_);
    m.velocity_limits_.setConstant(m.nq_, kInfinity);
    for (int i = 0; i < m.num_base_coordinates(); ++i) {
      const double bound = i < 3 ? kInfinity : RobotModel::kBaseRotationBound;
      m.q_lower_[i] = -bound;
      m.q_upper_[i] = bound;
    }
    for (const Joint& joint : m.joints_) {
      if (joint.q_index < 0) continue;
      m.q_lower_[joint.q_index] = joint.lower;
      m.q_upper_[joint.q_index] = joint.upper;
      if (joint.velocity_limit > 0.0) m.velocity_limits_[joint.q_index] = joint.velocity_limit;
    }
  }

  void assign_rigid_bodies() {
    int bodies = 0;
    model_.links_[0].rigid_body = bodies++;
    for (const Joint& joint : model_.joints_) {  // depth-first: parents first
      Link& child = model_.links_[static_cast<size_t>(joint.child_link)];
      child.rigid_body = joint.type == JointType::kFixed
                             ? model_.links_[static_cast<size_t>(joint.parent_link)].rigid_body
                             : bodies++;
    }
  }

  int spec_link(const std::string& name, const std::string& field) const {
    const auto it = model_.link_names_.find(name);
    require(it != model_.link_names_.end(),
            spec_where(field) + "link '" + name + "' does not exist in " + urdf_source_);
    return it->second;
  }

  void add_fingertips_and_palm(const HandSpec& spec) {
    for (size_t i = 0; i < spec.fingertips.size(); ++i) {
      const FingertipSpec& f = spec.fingertips[i];
      Fingertip tip;
      tip.name = f.name;
      tip.link = spec_link(f.link, "fingertips[" + std::to_string(i) + "].link");
      tip.p_LC = f.contact_point;
      tip.radius = f.radius;
      model_.fingertips_.push_back(tip);
    }
    model_.palm_.link = spec_link(spec.palm.link, "palm.link");
    model_.palm_.p_LO = spec.palm.origin;
    model_.palm_.normal_L = spec.palm.normal;
    model_.palm_.finger_direction_L = spec.palm.finger_direction;
  }

  void add_couplings() {
    RobotModel& m = model_;
    for (size_t j = 0; j < m.joints_.size(); ++j) {
      Joint& joint = m.joints_[j];
      if (!joint.mimic) continue;
      const std::string& leader = mimic_leader_names_.at(joint.name);
      joint.mimic->leader_joint = m.joint_names_.at(leader);
      m.couplings_.push_back({static_cast<int>(j), joint.mimic->leader_joint,
                              joint.mimic->multiplier, joint.mimic->offset});
    }
    m.coupling_A_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m.couplings_.size()), m.nq_);
    m.coupling_b_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.couplings_.size()));
    for (size_t r = 0; r < m.couplings_.size(); ++r) {
      const CouplingConstraint& c = m.couplings_[r];
      const auto row = static_cast<Eigen::Index>(r);
      m.coupling_A_(row, m.joints_[static_cast<size_t>(c.follower_joint)].q_index) += 1.0;
      m.coupling_A_(row, m.joints_[static_cast<size_t>(c.leader_joint)].q_index) -= c.multiplier;
      m.coupling_b_[row] = -c.offset;
    }
  }

  void add_nominal_configuration(const HandSpec& spec) {
    RobotModel& m = model_;
    m.nominal_q_ = Eigen::VectorXd::Zero(m.nq_);
    std::set<int> named;
    for (const auto& [name, value] : spec.nominal_joints) {
      const std::string field = "nominal_joints." + name;
      const auto it = m.joint_names_.find(name);
      require(it != m.joint_names_.end(),
              spec_where(field) + "joint '" + name + "' does not exist in " + urdf_source_);
      const Joint& joint = m.joints_[static_cast<size_t>(it->second)];
      require(joint.q_index >= 0, spec_where(field) + "joint '" + name + "' is fixed");
      require(value >= joint.lower && value <= joint.upper,
              spec_where(field) + "value " + std::to_string(value) + " is outside the limits [" +
                  std::to_string(joint.lower) + ", " + std::to_string(joint.upper) + "]");
      m.nominal_q_[joint.q_index] = value;
      named.insert(joint.q_index);
    }
    for (const Joint& joint : m.joints_) {
      if (joint.q_index < 0 || named.contains(joint.q_index) || joint.mimic) continue;
      m.nominal_q_[joint.q_index] = std::clamp(0.0, joint.lower, joint.upper);
    }
    // Unnamed followers follow their (now final) leaders so the nominal pose obeys the coupling.
    for (const CouplingConstraint& c : m.couplings_) {
      const Joint& follower = m.joints_[static_cast<size_t>(c.follower_joint)];
      if (named.contains(follower.q_index)) continue;
      const double leader = m.nominal_q_[m.joints_[static_cast<size_t>(c.leader_joint)].q_index];
      m.nominal_q_[follower.q_index] =
          std::clamp(c.multiplier * leader + c.offset, follower.lower, follower.upper);
    }
  }

  void add_collision_pairs(const HandSpec& spec) {
    RobotModel& m = model_;
    std::set<std::pair<int, int>> adjacent_bodies;
    for (const Joint& joint : m.joints_) {
      const int a = m.links_[static_cast<size_t>(joint.parent_link)].rigid_body;
      const int b = m.links_[static_cast<size_t>(joint.child_link)].rigid_body;
      adjacent_bodies.emplace(std::min(a, b), std::max(a, b));
    }
    std::set<std::pair<int, int>> ignored;
    for (size_t i = 0; i < spec.ignore_collision_pairs.size(); ++i) {
      const std::string field = "ignore_collision_pairs[" + std::to_string(i) + "]";
      const int a = spec_link(spec.ignore_collision_pairs[i].first, field);
      const int b = spec_link(spec.ignore_collision_pairs[i].second, field);
      ignored.emplace(std::min(a, b), std::max(a, b));
    }
    const int n = static_cast<int>(m.links_.size());
    for (int a = 0; a < n; ++a) {
      const Link& la = m.links_[static_cast<size_t>(a)];
      if (la.collision_shapes.empty()) continue;
      for (int b = a + 1; b < n; ++b) {
        const Link& lb = m.links_[static_cast<size_t>(b)];
        if (lb.collision_shapes.empty() || la.rigid_body == lb.rigid_body) continue;
        const std::pair<int, int> bodies(std::min(la.rigid_body, lb.rigid_body),
                                         std::max(la.rigid_body, lb.rigid_body));
        if (adjacent_bodies.contains(bodies) || ignored.contains({a, b})) continue;
        m.collision_pairs_.emplace_back(a, b);
      }
    }
  }

  void add_warnings() {
    RobotModel& m = model_;
    for (const Link& link : m.links_) {
      if (link.parent_joint < 0 || !link.collision_shapes.empty()) continue;
      if (m.joints_[static_cast<size_t>(link.parent_joint)].is_actuated_coordinate()) {
        m.warnings_.push_back("link '" + link.name +
                              "' moves with a joint but has no collision geometry: its "
                              "collisions are not checked");
      }
    }
    for (const Fingertip& tip : m.fingertips_) {
      if (m.links_[static_cast<size_t>(tip.link)].collision_shapes.empty()) {
        m.warnings_.push_back("fingertip '" + tip.name + "': link '" +
                              m.links_[static_cast<size_t>(tip.link)].name +
                              "' has no collision geometry");
      }
    }
  }

  std::string urdf_source_;
  std::string spec_source_;
  const MeshResolver& mesh_resolver_;
  std::map<std::string, size_t> document_rank_;
  std::map<std::string, std::string> mimic_leader_names_;  // follower -> leader joint name
  RobotModel model_;
};

RobotModelPtr RobotModel::from_strings(const std::string& urdf_text, const std::string& hand_spec_text,
                                       const MeshResolver& mesh_resolver,
                                       const std::string& urdf_source,
                                       const std::string& hand_spec_source) {
  return RobotModelBuilder(urdf_source, hand_spec_source, mesh_resolver)
      .build(urdf_text, hand_spec_text);
}

RobotModelPtr RobotModel::from_files(const std::string& urdf_path, const std::string& hand_spec_path) {
  const std::string urdf_text = read_file(urdf_path, "URDF file");
  const std::string spec_text = read_file(hand_spec_path, "hand spec file");
  const std::filesystem::path urdf_directory = std::filesystem::path(urdf_path).parent_path();
  const MeshResolver resolve_next_to_urdf = [&](const std::string& filename) {
    std::string name = filename;
    if (name.rfind("file://", 0) == 0) name = name.substr(7);
    require(name.find("://") == std::string::npos,
            "mesh '" + filename + "': URIs such as package:// are not supported; use a path "
            "relative to the URDF");
    const std::filesystem::path path(name);
    return read_file(path.is_absolute() ? path : urdf_directory / path, "mesh file");
  };
  return from_strings(urdf_text, spec_text, resolve_next_to_urdf, urdf_path, hand_spec_path);
}

int RobotModel::link_index(const std::string& link_name) const {
  const auto it = link_names_.find(link_name);
  require(it != link_names_.end(), "robot '" + name_ + "': unknown link '" + link_name + "'");
  return it->second;
}

int RobotModel::joint_index(const std::string& joint_name) const {
  const auto it = joint_names_.find(joint_name);
  require(it != joint_names_.end(), "robot '" + name_ + "': unknown joint '" + joint_name + "'");
  return it->second;
}

int RobotModel::coordinate_index(const std::string& joint_name) const {
  const Joint& j = joint(joint_index(joint_name));
  require(j.q_index >= 0, "robot '" + name_ + "': joint '" + joint_name + "' is fixed");
  return j.q_index;
}

int RobotModel::num_collision_shapes() const {
  int count = 0;
  for (const Link& link : links_) count += static_cast<int>(link.collision_shapes.size());
  return count;
}

}  // namespace frogger
