// libFuzzer harness: a robot from bytes, as RegisterRobot receives it (URDF text, hand spec
// JSON text, uploaded mesh files), through
//   1. parse_hand_spec (on its own, so the spec is exercised whatever the URDF),
//   2. check_urdf_document (on its own),
//   3. RobotModel::from_strings with a resolver over the uploaded files (the whole build:
//      urdfdom, collision shapes, convex hulls of meshes, coordinates, couplings, nominal q,
//      collision pairs), then forward kinematics and fingertip Jacobians at the nominal q.
//
// Input: URDF, then "\n@@@@\n" and the hand spec, then per uploaded mesh "\n@@@@\n",
// its filename, "\n" and its bytes. A missing part is empty.
//
// InputError is the expected answer to bad bytes. Any other exception, a crash, a model that
// breaks its invariants (checked below) or an opened file (file_canary.hpp) is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "file_canary.hpp"
#include "fuzz_check.hpp"
#include "robot/hand_spec.hpp"
#include "robot/kinematics.hpp"
#include "robot/kinematics_data.hpp"
#include "robot/robot_model.hpp"
#include "robot/urdf_validation.hpp"

namespace {

using frogger::InputError;

constexpr std::string_view kSeparator = "\n@@@@\n";

struct RobotInput {
  std::string urdf;
  std::string hand_spec;
  std::map<std::string, std::string> meshes;
};

RobotInput split_input(std::string_view input) {
  std::vector<std::string_view> parts;
  for (;;) {
    const std::size_t at = input.find(kSeparator);
    parts.push_back(input.substr(0, at));
    if (at == std::string_view::npos) break;
    input.remove_prefix(at + kSeparator.size());
  }
  RobotInput result;
  result.urdf = std::string(parts[0]);
  if (parts.size() > 1) result.hand_spec = std::string(parts[1]);
  for (std::size_t i = 2; i < parts.size(); ++i) {
    const std::size_t newline = parts[i].find('\n');
    const std::string_view name = parts[i].substr(0, newline);
    const std::string_view bytes =
        newline == std::string_view::npos ? std::string_view() : parts[i].substr(newline + 1);
    result.meshes.emplace(std::string(name), std::string(bytes));
  }
  return result;
}

void check_unit(const Eigen::Vector3d& v, const char* what) {
  FUZZ_CHECK(v.allFinite() && std::abs(v.norm() - 1.0) < 1e-9, what);
}

void check_hand_spec(const frogger::HandSpec& spec) {
  FUZZ_CHECK(!spec.name.empty(), "spec name non-empty");
  FUZZ_CHECK(!spec.fingertips.empty(), "spec has fingertips");
  for (const frogger::FingertipSpec& tip : spec.fingertips) {
    FUZZ_CHECK(tip.contact_point.allFinite(), "fingertip contact point finite");
    FUZZ_CHECK(std::isfinite(tip.radius) && tip.radius > 0.0, "fingertip radius finite > 0");
  }
  FUZZ_CHECK(spec.palm.origin.allFinite(), "palm origin finite");
  check_unit(spec.palm.normal, "palm normal unit");
  check_unit(spec.palm.finger_direction, "palm finger direction unit");
  FUZZ_CHECK(std::abs(spec.palm.normal.dot(spec.palm.finger_direction)) <= 1e-3 + 1e-12,
             "palm axes orthogonal");
  for (const auto& [joint, value] : spec.nominal_joints) {
    FUZZ_CHECK(std::isfinite(value), "nominal joint value finite");
  }
}

void check_document_facts(const frogger::UrdfDocumentFacts& facts) {
  std::set<std::string> names;
  for (const std::string& name : facts.joint_names_in_document_order) {
    FUZZ_CHECK(!name.empty(), "joint names non-empty");
    FUZZ_CHECK(names.insert(name).second, "joint names unique");
  }
}

void check_model(const frogger::RobotModel& model) {
  const int nq = model.nq();
  const int nb = model.num_base_coordinates();
  const auto num_links = static_cast<int>(model.links().size());
  const auto num_joints = static_cast<int>(model.joints().size());
  FUZZ_CHECK(num_links >= 1 && num_joints == num_links - 1, "a tree: links = joints + 1");
  FUZZ_CHECK(static_cast<int>(model.coordinate_names().size()) == nq, "one name per coordinate");
  FUZZ_CHECK(static_cast<int>(model.coordinate_joints().size()) == nq, "one joint per coordinate");
  FUZZ_CHECK(model.q_lower().size() == nq && model.q_upper().size() == nq &&
                 model.velocity_limits().size() == nq && model.nominal_q().size() == nq,
             "bound vectors have size nq");
  for (int i = 0; i < nq; ++i) {
    FUZZ_CHECK(model.q_lower()[i] <= model.q_upper()[i], "q_lower <= q_upper (and not NaN)");
    FUZZ_CHECK(std::isfinite(model.nominal_q()[i]), "nominal q finite");
    FUZZ_CHECK(model.nominal_q()[i] >= model.q_lower()[i] && model.nominal_q()[i] <= model.q_upper()[i],
               "nominal q within the bounds");
    FUZZ_CHECK(model.velocity_limits()[i] > 0.0, "velocity limits > 0");
    const int joint = model.coordinate_joints()[static_cast<std::size_t>(i)];
    if (i < nb) {
      FUZZ_CHECK(joint == -1, "base coordinates have no joint");
    } else {
      FUZZ_CHECK(joint >= 0 && joint < num_joints && model.joint(joint).q_index == i,
                 "coordinate <-> joint");
      FUZZ_CHECK(std::isfinite(model.q_lower()[i]) && std::isfinite(model.q_upper()[i]),
                 "joint bounds finite");
    }
  }
  FUZZ_CHECK(model.links()[0].parent_joint == -1, "link 0 is the root");
  for (int j = 0; j < num_joints; ++j) {
    const frogger::Joint& joint = model.joint(j);
    FUZZ_CHECK(joint.parent_link >= 0 && joint.parent_link < joint.child_link &&
                   joint.child_link < num_links,
               "joint links valid, parent before child");
    FUZZ_CHECK(model.link(joint.child_link).parent_joint == j, "child link's parent joint");
    FUZZ_CHECK(joint.X_PJ.matrix().allFinite(), "joint origin finite");
    FUZZ_CHECK((joint.X_PJ.linear().transpose() * joint.X_PJ.linear() - Eigen::Matrix3d::Identity())
                       .norm() < 1e-9,
               "joint origin rotation orthonormal");
    if (joint.is_actuated_coordinate()) {
      check_unit(joint.axis, "joint axis unit");
      FUZZ_CHECK(joint.q_index >= nb && joint.q_index < nq, "actuated joint has a coordinate");
    } else {
      FUZZ_CHECK(joint.q_index == -1, "fixed joint has no coordinate");
    }
    if (joint.mimic) {
      FUZZ_CHECK(joint.mimic->leader_joint >= 0 && joint.mimic->leader_joint < num_joints &&
                     joint.mimic->leader_joint != j,
                 "mimic leader valid");
      FUZZ_CHECK(std::isfinite(joint.mimic->multiplier) && std::isfinite(joint.mimic->offset),
                 "mimic numbers finite");
    }
  }
  for (const frogger::Link& link : model.links()) {
    FUZZ_CHECK(link.rigid_body >= 0 && link.rigid_body < num_links, "rigid body id valid");
    for (const int j : link.supporting_joints) {
      FUZZ_CHECK(j >= 0 && j < num_joints && model.joint(j).is_actuated_coordinate(),
                 "supporting joints are actuated joints");
    }
    for (const frogger::CollisionShape& shape : link.collision_shapes) {
      FUZZ_CHECK(shape.geometry != nullptr, "collision shape has FCL geometry");
      FUZZ_CHECK(shape.X_LG.matrix().allFinite(), "collision origin finite");
      FUZZ_CHECK(std::isfinite(shape.radius) && std::isfinite(shape.length) && shape.box_size.allFinite(),
                 "shape dimensions finite");
      if (shape.type == frogger::ShapeType::kConvexMesh) {
        FUZZ_CHECK(shape.hull_vertices && shape.hull_triangles, "mesh shape has a hull");
        const auto nv = static_cast<int>(shape.hull_vertices->size());
        FUZZ_CHECK(nv >= 4 && shape.hull_triangles->size() >= 4, "hull is a solid");
        for (const Eigen::Vector3d& v : *shape.hull_vertices) FUZZ_CHECK(v.allFinite(), "hull finite");
        for (const Eigen::Vector3i& t : *shape.hull_triangles) {
          FUZZ_CHECK((t.array() >= 0).all() && (t.array() < nv).all(), "hull indices valid");
        }
      }
    }
  }
  for (const frogger::Fingertip& tip : model.fingertips()) {
    FUZZ_CHECK(tip.link >= 0 && tip.link < num_links, "fingertip link valid");
    FUZZ_CHECK(std::isfinite(tip.radius) && tip.radius > 0.0 && tip.p_LC.allFinite(), "fingertip finite");
  }
  FUZZ_CHECK(!model.fingertips().empty(), "a hand has fingertips");
  FUZZ_CHECK(model.palm().link >= 0 && model.palm().link < num_links, "palm link valid");
  for (const auto& [a, b] : model.collision_pairs()) {
    FUZZ_CHECK(a >= 0 && a < b && b < num_links, "collision pair (a < b) valid");
    FUZZ_CHECK(!model.link(a).collision_shapes.empty() && !model.link(b).collision_shapes.empty(),
               "collision pair links have geometry");
  }
  const auto rows = static_cast<Eigen::Index>(model.couplings().size());
  FUZZ_CHECK(model.coupling_A().rows() == rows && model.coupling_A().cols() == nq &&
                 model.coupling_b().size() == rows,
             "coupling matrix shape");
  FUZZ_CHECK(model.coupling_A().allFinite() && model.coupling_b().allFinite(), "couplings finite");

  // Kinematics at the nominal configuration: every pose and fingertip Jacobian finite.
  frogger::KinematicsData data(model);
  frogger::forward_kinematics(model, data, model.nominal_q());
  for (int l = 0; l < num_links; ++l) {
    FUZZ_CHECK(data.R_WL[static_cast<std::size_t>(l)].allFinite() &&
                   data.p_WL[static_cast<std::size_t>(l)].allFinite(),
               "link poses finite at the nominal q");
  }
  Eigen::Matrix3Xd J(3, nq);
  for (const frogger::Fingertip& tip : model.fingertips()) {
    FUZZ_CHECK(frogger::point_position(data, tip.link, tip.p_LC).allFinite(),
               "fingertip position finite at the nominal q");
    frogger::point_jacobian(model, data, tip.link, tip.p_LC, J);
    FUZZ_CHECK(J.allFinite(), "fingertip Jacobian finite at the nominal q");
  }
}

frogger::fuzz::FileCanary& canary() {
  static frogger::fuzz::FileCanary instance;
  return instance;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  frogger::fuzz::plant_mesh_canaries(canary());  // link meshes go through assimp too
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const RobotInput input = split_input(std::string_view(reinterpret_cast<const char*>(data), size));

  try {
    check_hand_spec(frogger::parse_hand_spec(input.hand_spec, "hand_spec"));
  } catch (const InputError&) {
  }
  try {
    check_document_facts(frogger::check_urdf_document(input.urdf, "urdf"));
  } catch (const InputError&) {
  }

  // The uploaded files by exact name, as the server's resolver finds them first.
  const frogger::MeshResolver resolver = [&input](const std::string& filename) {
    const auto it = input.meshes.find(filename);
    if (it == input.meshes.end()) throw InputError("meshes: no uploaded file '" + filename + "'");
    return it->second;
  };
  try {
    const frogger::RobotModelPtr model =
        frogger::RobotModel::from_strings(input.urdf, input.hand_spec, resolver, "urdf", "hand_spec");
    FUZZ_CHECK(model != nullptr, "from_strings returns a model or throws");
    check_model(*model);
  } catch (const InputError&) {
  }
  canary().check();
  return 0;
}
