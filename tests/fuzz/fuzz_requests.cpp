// libFuzzer harness: request conversion, proto bytes → engine inputs, as the service runs it
// before any work (server/proto_conversions.hpp):
//   Refine / Evaluate / Generate / RefineStream setup: object_pose → to_isometry, options →
//     to_refine_settings; every candidate (grasp, stream candidate) → to_configuration on a
//     built-in robot (floating allegro_rh, fixed-base fr3_allegro_rh, mimic barrett_bh280,
//     picked by robot_id);
//   RegisterObject → to_object_source, then for a primitive the model the registry builds
//     (ObjectModel::from_primitive); RegisterRobot → to_robot_source.
//
// Input: one selector byte (mod 6: Refine, Generate, Evaluate, RefineStreamRequest,
// RegisterObject, RegisterRobot), then the serialized message. Bytes that do not parse as
// the message are rejected. InputError is the expected answer to a bad request; any other
// exception, a crash, or converted values that break their invariants (checked below: finite,
// in the documented ranges, unit rotations, sizes that match the robot) is a finding.
// Not covered: Evaluate's SimulationOptions (their check lives in the MuJoCo build) and
// Generate's num_grasps / time_limit (checked inside GraspService::Generate).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <variant>

#include "common/error.hpp"
#include "frogger/v1/frogger.pb.h"
#include "fuzz_check.hpp"
#include "object/object_model.hpp"
#include "proto_conversions.hpp"
#include "robot/builtin_robots.hpp"

namespace {

namespace v1 = frogger::v1;
using frogger::InputError;
using frogger::server::RefineSettings;

struct Robots {
  frogger::RobotModelPtr floating = frogger::load_builtin_robot("allegro_rh");
  frogger::RobotModelPtr fixed = frogger::load_builtin_robot("fr3_allegro_rh");
  frogger::RobotModelPtr mimic = frogger::load_builtin_robot("barrett_bh280");
};

const Robots& robots() {
  static const Robots instance;
  return instance;
}

const frogger::RobotModel& robot_for(const std::string& robot_id) {
  const Robots& r = robots();
  if (robot_id == "fr3_allegro_rh") return *r.fixed;
  if (robot_id == "barrett_bh280") return *r.mimic;
  if (robot_id == "allegro_rh" || robot_id.empty()) return *r.floating;
  switch (robot_id.size() % 3) {
    case 0: return *r.floating;
    case 1: return *r.fixed;
    default: return *r.mimic;
  }
}

void check_positive(double value, const char* what) {
  FUZZ_CHECK(std::isfinite(value) && value > 0.0, what);
}

void check_settings(const RefineSettings& s) {
  check_positive(s.friction_coefficient, "friction_coefficient finite > 0");
  FUZZ_CHECK(s.pyramid_sides >= 3 && s.pyramid_sides <= 64, "pyramid_sides in [3, 64]");
  FUZZ_CHECK(std::isfinite(s.min_normalized_min_weight) && s.min_normalized_min_weight < 1.0,
             "l_bar finite < 1");
  FUZZ_CHECK(std::isfinite(s.min_distance) && s.min_distance >= 0.0, "min_distance >= 0");
  FUZZ_CHECK(!s.fingertip_penetration ||
                 (std::isfinite(*s.fingertip_penetration) && *s.fingertip_penetration >= 0.0),
             "fingertip_penetration unset or >= 0");
  const frogger::server::FeasibilityTolerances& t = s.tolerances;
  for (const double tol : {t.joint_limits, t.surface, t.collision, t.min_weight, t.coupling,
                           t.force_closure, t.edge_margin}) {
    check_positive(tol, "tolerances finite > 0");
  }
  check_positive(s.xtol_rel, "xtol_rel finite > 0");
  check_positive(s.xtol_abs, "xtol_abs finite > 0");
  FUZZ_CHECK(s.max_evaluations >= 1 && s.max_evaluations <= 1'000'000, "max_evaluations range");
  if (s.solve_time_limit_s) {
    check_positive(*s.solve_time_limit_s, "solve_time_limit finite > 0");
  }
  check_positive(s.trial_time_limit_s, "trial_time_limit finite > 0");
  FUZZ_CHECK(s.max_solves_per_trial >= 0 && s.max_solves_per_trial <= 1'000'000,
             "max_solves_per_trial range");
  FUZZ_CHECK(std::isfinite(s.edge_margin) && s.edge_margin >= 0.0 && s.edge_margin <= 0.02,
             "edge_margin in [0, 0.02]");
}

void check_isometry(const Eigen::Isometry3d& X) {
  FUZZ_CHECK(X.matrix().allFinite(), "pose finite");
  FUZZ_CHECK((X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-9,
             "pose rotation orthonormal");
  FUZZ_CHECK(X.linear().determinant() > 0.0, "pose rotation proper");
}

void check_configuration(const frogger::RobotModel& robot, const frogger::Configuration& c) {
  FUZZ_CHECK(c.base.p_WB.allFinite(), "base position finite");
  FUZZ_CHECK(c.base.q_WB.coeffs().allFinite() && std::abs(c.base.q_WB.norm() - 1.0) < 1e-9,
             "base orientation a unit quaternion");
  FUZZ_CHECK(c.joint_positions.size() == robot.nq() - robot.num_base_coordinates(),
             "one joint position per joint coordinate");
  FUZZ_CHECK(c.joint_positions.allFinite(), "joint positions finite");
}

void convert_candidates(const frogger::RobotModel& robot,
                        const google::protobuf::RepeatedPtrField<v1::Candidate>& candidates,
                        const std::string& field) {
  for (int i = 0; i < candidates.size(); ++i) {
    check_configuration(robot, frogger::server::to_configuration(
                                   robot, candidates[i], field + "[" + std::to_string(i) + "]"));
  }
}

// What GraspService::prepare converts, for any of the requests that carry a scene.
template <typename Request>
void convert_scene(const Request& request) {
  if (request.has_object_pose()) {
    check_isometry(frogger::server::to_isometry(request.object_pose(), "object_pose"));
  }
  check_settings(frogger::server::to_refine_settings(request.options(), "options"));
}

void check_object_model(const frogger::ObjectModel& model) {
  const frogger::AxisAlignedBox& box = model.bounding_box();
  FUZZ_CHECK(box.lower.allFinite() && box.upper.allFinite() &&
                 (box.lower.array() < box.upper.array()).all(),
             "primitive AABB finite and non-empty");
  const frogger::MassProperties& mass = model.mass_properties();
  FUZZ_CHECK(std::isfinite(mass.volume) && mass.volume > 0.0, "primitive volume finite > 0");
  FUZZ_CHECK(std::isfinite(mass.mass) && mass.mass > 0.0 && mass.inertia.allFinite(),
             "primitive mass and inertia finite");
  FUZZ_CHECK(!model.mesh().faces.empty() && model.mesh().faces.size() <= 200'000,
             "primitive tessellation bounded");
  FUZZ_CHECK(std::isfinite(model.mean_edge_length()) && model.mean_edge_length() > 0.0,
             "primitive mean edge length finite > 0");
  FUZZ_CHECK(model.signed_distance(Eigen::Vector3d::Zero()) < 0.0, "primitive centre inside");
  const Eigen::Vector3d far = 2.0 * box.upper + Eigen::Vector3d::Constant(1.0);
  const double outside = model.signed_distance(far);
  FUZZ_CHECK(std::isfinite(outside) && outside > 0.0, "point beyond the AABB outside");
}

void convert_object(const v1::RegisterObjectRequest& request) {
  const frogger::server::ObjectSource source = frogger::server::to_object_source(request);
  if (const auto* mesh = std::get_if<frogger::server::MeshObjectSource>(&source)) {
    FUZZ_CHECK(!mesh->bytes.empty(), "mesh bytes non-empty");
    check_positive(mesh->scale, "mesh scale finite > 0");
    FUZZ_CHECK(mesh->convex_pieces.size() <= 1024, "at most 1024 convex pieces");
    for (const frogger::server::MeshFileSource& piece : mesh->convex_pieces) {
      FUZZ_CHECK(!piece.bytes.empty(), "piece bytes non-empty");
      check_positive(piece.scale, "piece scale finite > 0");
    }
    return;  // loading the bytes is the mesh_loader harness's part
  }
  const auto model = frogger::ObjectModel::from_primitive(std::get<frogger::Primitive>(source));
  FUZZ_CHECK(model != nullptr, "from_primitive returns a model or throws");
  check_object_model(*model);
}

void convert_robot(const v1::RegisterRobotRequest& request) {
  const frogger::server::RobotSource source = frogger::server::to_robot_source(request);
  FUZZ_CHECK(!source.urdf.empty() && !source.hand_spec.empty(), "URDF and hand spec non-empty");
  FUZZ_CHECK(static_cast<int>(source.meshes.size()) == request.meshes_size(), "every mesh kept");
  std::set<std::string> names;
  for (const auto& [filename, bytes] : source.meshes) {
    FUZZ_CHECK(!filename.empty(), "mesh filename non-empty");
    FUZZ_CHECK(names.insert(filename).second, "mesh filenames unique");
  }
  // Building the model is the robot_model harness's part.
}

template <typename Message>
bool parse(Message& message, const std::uint8_t* data, std::size_t size) {
  return size <= static_cast<std::size_t>(std::numeric_limits<int>::max()) &&
         message.ParseFromArray(data, static_cast<int>(size));
}

int convert(std::uint8_t selector, const std::uint8_t* data, std::size_t size) {
  switch (selector % 6) {
    case 0: {
      v1::RefineRequest request;
      if (!parse(request, data, size)) return -1;
      convert_scene(request);
      convert_candidates(robot_for(request.robot_id()), request.candidates(), "candidates");
      return 0;
    }
    case 1: {
      v1::GenerateRequest request;
      if (!parse(request, data, size)) return -1;
      convert_scene(request);
      return 0;
    }
    case 2: {
      v1::EvaluateRequest request;
      if (!parse(request, data, size)) return -1;
      convert_scene(request);
      convert_candidates(robot_for(request.robot_id()), request.grasps(), "grasps");
      return 0;
    }
    case 3: {
      v1::RefineStreamRequest request;
      if (!parse(request, data, size)) return -1;
      if (request.has_setup()) {
        convert_scene(request.setup());
      } else if (request.has_candidate()) {
        // A stream's candidates belong to its setup's robot; try all three.
        const Robots& r = robots();
        for (const frogger::RobotModelPtr& robot : {r.floating, r.fixed, r.mimic}) {
          try {
            check_configuration(*robot, frogger::server::to_configuration(
                                            *robot, request.candidate(), "candidate"));
          } catch (const InputError&) {
          }
        }
      }
      return 0;
    }
    case 4: {
      v1::RegisterObjectRequest request;
      if (!parse(request, data, size)) return -1;
      convert_object(request);
      return 0;
    }
    default: {
      v1::RegisterRobotRequest request;
      if (!parse(request, data, size)) return -1;
      convert_robot(request);
      return 0;
    }
  }
}

// protobuf logs every string field with invalid UTF-8 it parses: noise, not a finding.
void ignore_protobuf_log(google::protobuf::LogLevel, const char*, int, const std::string&) {}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(&ignore_protobuf_log);
  (void)robots();  // load the built-in robots once, outside the timed iterations
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return -1;
  try {
    return convert(data[0], data + 1, size - 1);
  } catch (const InputError&) {
    return 0;  // a clear rejection naming the field: the expected answer to a bad request
  }
}
