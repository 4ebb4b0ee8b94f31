#include "proto_conversions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "common/error.hpp"

namespace frogger::server {

namespace v1 = frogger::v1;

namespace {

constexpr double kUnitQuaternionTolerance = 1e-3;

std::string describe(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+inf" : "-inf";
  return std::to_string(value);
}

void require_finite(double value, const std::string& field) {
  require(std::isfinite(value), field + ": must be finite, got " + describe(value));
}

// Coordinates (positions, rotation vectors, joint values, sizes) beyond this are refused: far
// outside any scene, and their squares overflow: the rotation vector (1e200, 0, 0) has norm
// +inf and a NaN axis (found by tests/fuzz/fuzz_requests.cpp).
constexpr double kMaxCoordinate = 1e6;

void require_coordinate(double value, const std::string& field) {
  require_finite(value, field);
  if (std::abs(value) > kMaxCoordinate) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.6g", value);
    throw InputError(field + ": must be within [-1e6, 1e6], got " + text);
  }
}

Eigen::Vector3d to_vector(const v1::Vector3& v, const std::string& field) {
  require_coordinate(v.x(), field + ".x");
  require_coordinate(v.y(), field + ".y");
  require_coordinate(v.z(), field + ".z");
  return {v.x(), v.y(), v.z()};
}

void fill_vector(const Eigen::Vector3d& v, v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

Eigen::Quaterniond to_quaternion(const v1::Quaternion& q, const std::string& field) {
  require_finite(q.w(), field + ".w");
  require_finite(q.x(), field + ".x");
  require_finite(q.y(), field + ".y");
  require_finite(q.z(), field + ".z");
  Eigen::Quaterniond result(q.w(), q.x(), q.y(), q.z());
  const double norm = result.norm();
  require(std::abs(norm - 1.0) <= kUnitQuaternionTolerance,
          field + ": must be a unit quaternion (norm " + describe(norm) + ")");
  result.normalize();
  return result;
}

double positive(double value, const std::string& field) {
  require(std::isfinite(value) && value > 0.0,
          field + ": must be finite and > 0, got " + describe(value));
  return value;
}

// A primitive's radius, length or side (m): within [kMinDimension, kMaxCoordinate], so that its
// volume and inertia are finite and do not underflow to 0 (a sphere of radius 4e-265 had
// volume 0: found by tests/fuzz/fuzz_requests.cpp).
constexpr double kMinDimension = 1e-6;

double dimension(double value, const std::string& field) {
  positive(value, field);
  if (value < kMinDimension || value > kMaxCoordinate) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.6g", value);
    throw InputError(field + ": must be within [1e-6, 1e6] m, got " + text);
  }
  return value;
}

Eigen::Vector3d to_dimensions(const v1::Vector3& v, const std::string& field) {
  return {dimension(v.x(), field + ".x"), dimension(v.y(), field + ".y"),
          dimension(v.z(), field + ".z")};
}

}  // namespace

Eigen::Isometry3d to_isometry(const v1::Pose& pose, const std::string& field) {
  const BasePose base = to_base_pose(pose, field);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = base.q_WB.toRotationMatrix();
  X.translation() = base.p_WB;
  return X;
}

BasePose to_base_pose(const v1::Pose& pose, const std::string& field) {
  BasePose base;
  base.p_WB = to_vector(pose.position(), field + ".position");
  if (pose.has_orientation()) base.q_WB = to_quaternion(pose.orientation(), field + ".orientation");
  return base;
}

void fill_pose(const BasePose& base, v1::Pose* pose) {
  fill_vector(base.p_WB, pose->mutable_position());
  v1::Quaternion* q = pose->mutable_orientation();
  q->set_w(base.q_WB.w());
  q->set_x(base.q_WB.x());
  q->set_y(base.q_WB.y());
  q->set_z(base.q_WB.z());
}

void fill_pose(const Eigen::Isometry3d& X_AB, v1::Pose* pose) {
  BasePose base;
  base.p_WB = X_AB.translation();
  base.q_WB = Eigen::Quaterniond(X_AB.linear());
  fill_pose(base, pose);
}

RefineSettings to_refine_settings(const v1::RefineOptions& options, const std::string& field) {
  RefineSettings s;
  switch (options.method()) {
    case v1::METHOD_UNSPECIFIED:
    case v1::METHOD_FROGGER: s.method = RefineMethod::kFrogger; break;
    case v1::METHOD_WU: s.method = RefineMethod::kWu; break;
    default:
      throw InputError(field + ".method: unknown value " + std::to_string(options.method()));
  }
  switch (options.hessian_method()) {
    case v1::HESSIAN_METHOD_UNSPECIFIED:
    case v1::HESSIAN_METHOD_SMOOTH: s.hessian_method = HessianMethod::kSmooth; break;
    case v1::HESSIAN_METHOD_PAPER: s.hessian_method = HessianMethod::kPaper; break;
    default:
      throw InputError(field + ".hessian_method: unknown value " +
                       std::to_string(options.hessian_method()));
  }
  if (options.has_friction_coefficient()) {
    s.friction_coefficient = positive(options.friction_coefficient(), field + ".friction_coefficient");
  }
  if (options.has_pyramid_sides()) {
    require(options.pyramid_sides() >= 3 && options.pyramid_sides() <= 64,
            field + ".pyramid_sides: must be in [3, 64], got " +
                std::to_string(options.pyramid_sides()));
    s.pyramid_sides = static_cast<int>(options.pyramid_sides());
  }
  if (options.has_min_normalized_min_weight()) {
    const double l_bar = options.min_normalized_min_weight();
    require(std::isfinite(l_bar) && l_bar < 1.0,
            field + ".min_normalized_min_weight: must be finite and < 1 (m·l* ≤ 1), got " +
                describe(l_bar));
    s.min_normalized_min_weight = l_bar;
  }
  if (options.has_min_distance()) {
    s.min_distance = options.min_distance();
    require(std::isfinite(s.min_distance) && s.min_distance >= 0.0,
            field + ".min_distance: must be finite and >= 0, got " + describe(s.min_distance));
  }
  if (options.has_fingertip_penetration()) {
    s.fingertip_penetration = options.fingertip_penetration();
    require(std::isfinite(s.fingertip_penetration) && s.fingertip_penetration >= 0.0,
            field + ".fingertip_penetration: must be finite and >= 0, got " +
                describe(s.fingertip_penetration));
  }
  const v1::Tolerances& t = options.tolerances();
  const std::string tf = field + ".tolerances";
  if (t.has_joint_limits()) s.tolerances.joint_limits = positive(t.joint_limits(), tf + ".joint_limits");
  if (t.has_surface()) s.tolerances.surface = positive(t.surface(), tf + ".surface");
  if (t.has_collision()) s.tolerances.collision = positive(t.collision(), tf + ".collision");
  if (t.has_min_weight()) s.tolerances.min_weight = positive(t.min_weight(), tf + ".min_weight");
  if (t.has_coupling()) s.tolerances.coupling = positive(t.coupling(), tf + ".coupling");
  if (t.has_force_closure()) {
    s.tolerances.force_closure = positive(t.force_closure(), tf + ".force_closure");
  }
  if (t.has_edge_margin()) s.tolerances.edge_margin = positive(t.edge_margin(), tf + ".edge_margin");
  if (options.has_xtol_rel()) s.xtol_rel = positive(options.xtol_rel(), field + ".xtol_rel");
  if (options.has_xtol_abs()) s.xtol_abs = positive(options.xtol_abs(), field + ".xtol_abs");
  if (options.has_max_evaluations()) {
    require(options.max_evaluations() >= 1 && options.max_evaluations() <= 1'000'000,
            field + ".max_evaluations: must be in [1, 1000000], got " +
                std::to_string(options.max_evaluations()));
    s.max_evaluations = static_cast<int>(options.max_evaluations());
  }
  if (options.has_solve_time_limit()) {
    s.solve_time_limit_s = positive(options.solve_time_limit(), field + ".solve_time_limit");
  }
  if (options.has_trial_time_limit()) {
    s.trial_time_limit_s = positive(options.trial_time_limit(), field + ".trial_time_limit");
  }
  if (options.has_max_solves_per_trial()) {
    s.max_solves_per_trial = static_cast<int>(std::min<std::uint32_t>(
        options.max_solves_per_trial(), 1'000'000));
  }
  if (options.has_edge_margin()) {
    s.edge_margin = options.edge_margin();
    require(std::isfinite(s.edge_margin) && s.edge_margin >= 0.0 && s.edge_margin <= 0.02,
            field + ".edge_margin: must be finite and in [0, 0.02] m, got " + describe(s.edge_margin));
  }
  s.table = options.table();
  s.seed = options.seed();
  return s;
}

Configuration to_configuration(const RobotModel& robot, const v1::Candidate& candidate,
                               const std::string& field) {
  const int nb = robot.num_base_coordinates();
  const int nq = robot.nq();
  Configuration configuration;
  switch (candidate.configuration_case()) {
    case v1::Candidate::kQ: {
      const auto& values = candidate.q().values();
      require(values.size() == nq, field + ".q: expected " + std::to_string(nq) +
                                       " values (robot '" + robot.name() + "'), got " +
                                       std::to_string(values.size()));
      for (int i = 0; i < nq; ++i) {
        require_coordinate(values[i], field + ".q[" + std::to_string(i) + "] (" +
                                          robot.coordinate_names()[static_cast<size_t>(i)] + ")");
      }
      return configuration_from_absolute_q(robot, Eigen::Map<const Eigen::VectorXd>(values.data(), nq));
    }
    case v1::Candidate::kNamed: {
      const v1::NamedConfiguration& named = candidate.named();
      if (robot.has_floating_base()) {
        require(named.has_base_pose(), field + ".named.base_pose: required for the floating-base "
                                               "robot '" + robot.name() + "'");
        configuration.base = to_base_pose(named.base_pose(), field + ".named.base_pose");
      } else {
        require(!named.has_base_pose(), field + ".named.base_pose: must be unset, robot '" +
                                            robot.name() + "' has a fixed base");
      }
      configuration.joint_positions = robot.nominal_q().tail(nq - nb);
      std::set<std::string> seen;
      for (int i = 0; i < named.joints_size(); ++i) {
        const v1::JointPosition& joint = named.joints(i);
        const std::string jf = field + ".named.joints[" + std::to_string(i) + "]";
        int coordinate = -1;
        try {
          coordinate = robot.coordinate_index(joint.name());
        } catch (const InputError& error) {
          throw InputError(jf + ".name: " + error.what());
        }
        require(seen.insert(joint.name()).second,
                jf + ".name: joint '" + joint.name() + "' is given more than once");
        require_coordinate(joint.position(), jf + ".position ('" + joint.name() + "')");
        configuration.joint_positions[coordinate - nb] = joint.position();
      }
      return configuration;
    }
    case v1::Candidate::CONFIGURATION_NOT_SET: break;
  }
  throw InputError(field + ": set either q or named");
}

RobotSource to_robot_source(const v1::RegisterRobotRequest& request) {
  require(!request.urdf().empty(), "urdf: must not be empty");
  require(!request.hand_spec().empty(), "hand_spec: must not be empty");
  RobotSource source;
  source.urdf = request.urdf();
  source.hand_spec = request.hand_spec();
  std::set<std::string> seen;
  for (int i = 0; i < request.meshes_size(); ++i) {
    const v1::MeshFile& mesh = request.meshes(i);
    const std::string mf = "meshes[" + std::to_string(i) + "]";
    require(!mesh.filename().empty(), mf + ".filename: must not be empty");
    require(seen.insert(mesh.filename()).second,
            mf + ".filename: '" + mesh.filename() + "' is given more than once");
    source.meshes.emplace_back(mesh.filename(), mesh.data());
  }
  return source;
}

ObjectSource to_object_source(const v1::RegisterObjectRequest& request) {
  switch (request.source_case()) {
    case v1::RegisterObjectRequest::kMesh: {
      const v1::MeshSource& mesh = request.mesh();
      require(!mesh.data().empty(), "mesh.data: must not be empty");
      MeshObjectSource source;
      source.bytes = mesh.data();
      source.format = mesh.format();
      if (mesh.has_scale()) source.scale = positive(mesh.scale(), "mesh.scale");
      require(request.convex_pieces_size() <= 1024,
              "convex_pieces: at most 1024, got " + std::to_string(request.convex_pieces_size()));
      for (int i = 0; i < request.convex_pieces_size(); ++i) {
        const v1::MeshSource& piece = request.convex_pieces(i);
        const std::string field = "convex_pieces[" + std::to_string(i) + "]";
        require(!piece.data().empty(), field + ".data: must not be empty");
        MeshFileSource& out = source.convex_pieces.emplace_back();
        out.bytes = piece.data();
        out.format = piece.format();
        if (piece.has_scale()) out.scale = positive(piece.scale(), field + ".scale");
      }
      return source;
    }
    case v1::RegisterObjectRequest::kPrimitive: {
      require(request.convex_pieces_size() == 0,
              "convex_pieces: only for mesh objects (a primitive is simulated exactly)");
      const v1::Primitive& p = request.primitive();
      try {
        switch (p.shape_case()) {
          case v1::Primitive::kSphere:
            return Primitive::sphere(dimension(p.sphere().radius(), "primitive.sphere.radius"));
          case v1::Primitive::kBox:
            return Primitive::box(to_dimensions(p.box().size(), "primitive.box.size"));
          case v1::Primitive::kCylinder:
            return Primitive::cylinder(dimension(p.cylinder().radius(), "primitive.cylinder.radius"),
                                       dimension(p.cylinder().length(), "primitive.cylinder.length"));
          case v1::Primitive::kCapsule:
            return Primitive::capsule(dimension(p.capsule().radius(), "primitive.capsule.radius"),
                                      dimension(p.capsule().length(), "primitive.capsule.length"));
          case v1::Primitive::kEllipsoid:
            return Primitive::ellipsoid(
                to_dimensions(p.ellipsoid().semi_axes(), "primitive.ellipsoid.semi_axes"));
          case v1::Primitive::SHAPE_NOT_SET: break;
        }
      } catch (const InputError& error) {
        const std::string message = error.what();
        if (message.starts_with("primitive.")) throw;
        throw InputError("primitive: " + message);
      }
      throw InputError("primitive: set one of sphere, box, cylinder, capsule, ellipsoid");
    }
    case v1::RegisterObjectRequest::SOURCE_NOT_SET: break;
  }
  throw InputError("source: set either mesh or primitive");
}

void fill_robot_info(const CachedRobot& robot, v1::RobotInfo* info) {
  const RobotModel& model = *robot.model;
  info->set_robot_id(robot.id);
  info->set_name(model.name());
  info->set_builtin(robot.builtin);
  info->set_floating_base(model.has_floating_base());
  for (const std::string& name : model.coordinate_names()) info->add_coordinate_names(name);
  for (int i = 0; i < model.nq(); ++i) {
    info->add_q_lower(model.q_lower()[i]);
    info->add_q_upper(model.q_upper()[i]);
    info->add_nominal_q(model.nominal_q()[i]);
  }
  for (const Fingertip& tip : model.fingertips()) {
    v1::Fingertip* out = info->add_fingertips();
    out->set_name(tip.name);
    out->set_link(model.link(tip.link).name);
    fill_vector(tip.p_LC, out->mutable_p_lc());
    out->set_radius(tip.radius);
  }
  info->set_num_couplings(static_cast<std::uint32_t>(model.couplings().size()));
  for (const std::string& warning : model.warnings()) info->add_warnings(warning);
  info->set_memory_bytes(robot.memory_bytes);
}

void fill_object_info(const CachedObject& object, v1::ObjectInfo* info) {
  const ObjectModel& model = *object.model;
  info->set_object_id(object.id);
  info->set_name(object.name);
  info->set_builtin(object.builtin);
  info->set_memory_bytes(object.memory_bytes);
  info->set_convex_pieces(static_cast<std::uint32_t>(object.convex_pieces->size()));
  v1::ObjectReport* report = info->mutable_report();
  fill_vector(model.bounding_box().lower, report->mutable_aabb_min());
  fill_vector(model.bounding_box().upper, report->mutable_aabb_max());
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
  X_OB.linear() = model.oriented_box().axes;
  X_OB.translation() = model.oriented_box().center;
  fill_pose(X_OB, report->mutable_obb_pose());
  fill_vector(model.oriented_box().half_extents, report->mutable_obb_half_extents());
  report->set_watertight(model.report().watertight);
  report->set_volume(model.mass_properties().volume);
  const bool is_mesh = model.primitive() == nullptr;
  report->set_num_vertices(is_mesh ? model.report().vertex_count : 0);
  report->set_num_triangles(is_mesh ? model.report().triangle_count : 0);
  for (const std::string& warning : model.report().warnings) report->add_warnings(warning);
}

}  // namespace frogger::server
