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
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

void require_finite(double value, const std::string& field) {
  require(std::isfinite(value), field + ": must be finite, got " + describe(value));
}

// Finite and within [lo, hi]; the message names both the field and the range.
double in_range(double value, double lo, double hi, const std::string& field, const char* unit) {
  require_finite(value, field);
  require(value >= lo && value <= hi, field + ": must be in [" + describe(lo) + ", " +
                                          describe(hi) + "]" + unit + ", got " + describe(value));
  return value;
}

// Finite, > 0 and at most `hi`.
double positive_at_most(double value, double hi, const std::string& field, const char* unit) {
  require_finite(value, field);
  require(value > 0.0 && value <= hi, field + ": must be > 0 and at most " + describe(hi) + unit +
                                          ", got " + describe(value));
  return value;
}

Eigen::Vector3d to_position(const v1::Vector3& v, const std::string& field) {
  return {in_range(v.x(), -kMaxPosition, kMaxPosition, field + ".x", " m"),
          in_range(v.y(), -kMaxPosition, kMaxPosition, field + ".y", " m"),
          in_range(v.z(), -kMaxPosition, kMaxPosition, field + ".z", " m")};
}

Eigen::Vector3d to_dimensions(const v1::Vector3& v, const std::string& field) {
  return {in_range(v.x(), kMinDimension, kMaxDimension, field + ".x", " m"),
          in_range(v.y(), kMinDimension, kMaxDimension, field + ".y", " m"),
          in_range(v.z(), kMinDimension, kMaxDimension, field + ".z", " m")};
}

double to_dimension(double value, const std::string& field) {
  return in_range(value, kMinDimension, kMaxDimension, field, " m");
}

// A configuration coordinate (m or rad) of candidate q or a named joint.
void require_coordinate(double value, const std::string& field) {
  require_finite(value, field);
  require(std::abs(value) <= kMaxCoordinate,
          field + ": must be within ±" + describe(kMaxCoordinate) + " (m or rad), got " +
              describe(value));
}

void fill_vector(const Eigen::Vector3d& v, v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

Eigen::Quaterniond to_quaternion(const v1::Quaternion& q, const std::string& field) {
  // Components far outside [-1, 1] are named here; the norm check below refuses the rest.
  constexpr double kComponentBound = 2.0;
  in_range(q.w(), -kComponentBound, kComponentBound, field + ".w", "");
  in_range(q.x(), -kComponentBound, kComponentBound, field + ".x", "");
  in_range(q.y(), -kComponentBound, kComponentBound, field + ".y", "");
  in_range(q.z(), -kComponentBound, kComponentBound, field + ".z", "");
  Eigen::Quaterniond result(q.w(), q.x(), q.y(), q.z());
  const double norm = result.norm();
  require(std::abs(norm - 1.0) <= kUnitQuaternionTolerance,
          field + ": must be a unit quaternion (norm " + describe(norm) + ")");
  result.normalize();
  return result;
}

}  // namespace

double to_duration_seconds(double value, const std::string& field) {
  return positive_at_most(value, kMaxDurationSeconds, field, " s");
}

Eigen::Isometry3d to_isometry(const v1::Pose& pose, const std::string& field) {
  const BasePose base = to_base_pose(pose, field);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = base.q_WB.toRotationMatrix();
  X.translation() = base.p_WB;
  return X;
}

BasePose to_base_pose(const v1::Pose& pose, const std::string& field) {
  BasePose base;
  base.p_WB = to_position(pose.position(), field + ".position");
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
  switch (options.torque_reference()) {
    case v1::TORQUE_REFERENCE_UNSPECIFIED:
    case v1::TORQUE_REFERENCE_CENTER_OF_MASS: s.torques_about_center_of_mass = true; break;
    case v1::TORQUE_REFERENCE_OBJECT_ORIGIN: s.torques_about_center_of_mass = false; break;
    default:
      throw InputError(field + ".torque_reference: unknown value " + std::to_string(options.torque_reference()));
  }
  if (options.has_friction_coefficient()) {
    s.friction_coefficient =
        positive_at_most(options.friction_coefficient(), 10.0, field + ".friction_coefficient", "");
  }
  if (options.has_pyramid_sides()) {
    require(options.pyramid_sides() >= 3 && options.pyramid_sides() <= 64,
            field + ".pyramid_sides: must be in [3, 64], got " +
                std::to_string(options.pyramid_sides()));
    s.pyramid_sides = static_cast<int>(options.pyramid_sides());
  }
  if (options.has_min_normalized_min_weight()) {
    // The engine's range: l̄ in (0, 1] (m·l* ≤ 1; 0 or less would accept no force closure).
    const double l_bar = options.min_normalized_min_weight();
    require(std::isfinite(l_bar) && l_bar > 0.0 && l_bar <= 1.0,
            field + ".min_normalized_min_weight: must be in (0, 1] (m·l* ≤ 1), got " +
                describe(l_bar));
    s.min_normalized_min_weight = l_bar;
  }
  // The engine's ranges (refine_options.cpp): d_min below its activation distance of 3 cm,
  // d_pen in [0, 1 cm].
  if (options.has_min_distance()) {
    s.min_distance = in_range(options.min_distance(), 0.0, kMaxMinDistance, field + ".min_distance", " m");
  }
  if (options.has_fingertip_penetration()) {
    s.fingertip_penetration =
        in_range(options.fingertip_penetration(), 0.0, 0.01, field + ".fingertip_penetration", " m");
  }
  const v1::Tolerances& t = options.tolerances();
  const std::string tf = field + ".tolerances";
  // Tolerances beyond these would call anything feasible; they stay far from overflow too.
  if (t.has_joint_limits()) {
    s.tolerances.joint_limits = positive_at_most(t.joint_limits(), 1.0, tf + ".joint_limits", " rad or m");
  }
  if (t.has_surface()) s.tolerances.surface = positive_at_most(t.surface(), 0.1, tf + ".surface", " m");
  if (t.has_collision()) {
    s.tolerances.collision = positive_at_most(t.collision(), 0.1, tf + ".collision", " m");
  }
  if (t.has_min_weight()) s.tolerances.min_weight = positive_at_most(t.min_weight(), 1.0, tf + ".min_weight", "");
  if (t.has_coupling()) s.tolerances.coupling = positive_at_most(t.coupling(), 1.0, tf + ".coupling", " rad or m");
  if (t.has_force_closure()) {
    s.tolerances.force_closure = positive_at_most(t.force_closure(), 1e3, tf + ".force_closure", "");
  }
  if (t.has_edge_margin()) {
    s.tolerances.edge_margin = positive_at_most(t.edge_margin(), 0.02, tf + ".edge_margin", " m");
  }
  if (options.has_xtol_rel()) s.xtol_rel = positive_at_most(options.xtol_rel(), 1.0, field + ".xtol_rel", "");
  if (options.has_xtol_abs()) s.xtol_abs = positive_at_most(options.xtol_abs(), 1.0, field + ".xtol_abs", "");
  if (options.has_max_evaluations()) {
    require(options.max_evaluations() >= 1 && options.max_evaluations() <= 1'000'000,
            field + ".max_evaluations: must be in [1, 1000000], got " +
                std::to_string(options.max_evaluations()));
    s.max_evaluations = static_cast<int>(options.max_evaluations());
  }
  if (options.has_solve_time_limit()) {
    s.solve_time_limit_s = to_duration_seconds(options.solve_time_limit(), field + ".solve_time_limit");
  }
  if (options.has_trial_time_limit()) {
    s.trial_time_limit_s = to_duration_seconds(options.trial_time_limit(), field + ".trial_time_limit");
  }
  if (options.has_max_solves_per_trial()) {
    s.max_solves_per_trial = static_cast<int>(std::min<std::uint32_t>(
        options.max_solves_per_trial(), 1'000'000));
  }
  if (options.has_edge_margin()) {
    s.edge_margin = in_range(options.edge_margin(), 0.0, 0.02, field + ".edge_margin", " m");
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
  // More files than a URDF could reference (kMaxUrdfCollisions): refused before matching
  // names, which is linear in the files per reference.
  require(request.meshes_size() <= 1024,
          "meshes: at most 1024 files, got " + std::to_string(request.meshes_size()));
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

namespace {

PointCloudOptions to_reconstruction_options(const v1::ReconstructionOptions& options, const std::string& field) {
  PointCloudOptions out;
  if (options.has_grid_resolution()) {
    require(options.grid_resolution() >= 16 && options.grid_resolution() <= 256,
            field + ".grid_resolution: must be in [16, 256], got " + std::to_string(options.grid_resolution()));
    out.grid_resolution = static_cast<int>(options.grid_resolution());
  }
  if (options.has_neighbours()) {
    require(options.neighbours() >= 4 && options.neighbours() <= 64,
            field + ".neighbours: must be in [4, 64], got " + std::to_string(options.neighbours()));
    out.neighbours = static_cast<int>(options.neighbours());
  }
  if (options.has_outlier_std_ratio()) {
    out.outlier_std_ratio = in_range(options.outlier_std_ratio(), 0.0, 100.0, field + ".outlier_std_ratio", "");
  }
  return out;
}

// 3 N flattened values to N vectors; finiteness and ranges are the engine's to check (it names
// the point), the count is checked here.
std::vector<Eigen::Vector3d> to_points(const google::protobuf::RepeatedField<double>& values, const std::string& field,
                                       std::size_t max_points) {
  require(values.size() % 3 == 0,
          field + ": expected 3 values (x, y, z) per point, got " + std::to_string(values.size()) + " values");
  const auto n = static_cast<std::size_t>(values.size() / 3);
  require(n <= max_points, field + ": " + std::to_string(n) + " points, more than " + std::to_string(max_points));
  std::vector<Eigen::Vector3d> points(n);
  for (std::size_t i = 0; i < n; ++i) {
    points[i] = Eigen::Vector3d(values[static_cast<int>(3 * i)], values[static_cast<int>(3 * i + 1)],
                                values[static_cast<int>(3 * i + 2)]);
  }
  return points;
}

PointCloudObjectSource to_point_cloud_source(const v1::PointCloudSource& source) {
  PointCloudObjectSource out;
  out.options = to_reconstruction_options(source.options(), "point_cloud.options");
  out.cloud.points = to_points(source.points(), "point_cloud.points", out.options.max_points);
  out.cloud.normals = to_points(source.normals(), "point_cloud.normals", out.options.max_points);
  require(source.viewpoints_size() <= static_cast<int>(out.options.max_viewpoints),
          "point_cloud.viewpoints: at most " + std::to_string(out.options.max_viewpoints) + ", got " +
              std::to_string(source.viewpoints_size()));
  for (int i = 0; i < source.viewpoints_size(); ++i) {
    out.cloud.viewpoints.push_back(to_position(source.viewpoints(i), "point_cloud.viewpoints[" + std::to_string(i) + "]"));
  }
  require(static_cast<std::size_t>(source.view_of_point_size()) <= out.options.max_points,
          "point_cloud.view_of_point: more than " + std::to_string(out.options.max_points) + " entries");
  for (int i = 0; i < source.view_of_point_size(); ++i) {
    const std::uint32_t v = source.view_of_point(i);
    require(v < static_cast<std::uint32_t>(source.viewpoints_size()),
            "point_cloud.view_of_point[" + std::to_string(i) + "] = " + std::to_string(v) + " names no viewpoint (" +
                std::to_string(source.viewpoints_size()) + " given)");
    out.cloud.view_of_point.push_back(static_cast<std::int32_t>(v));
  }
  return out;
}

DepthObjectSource to_depth_source(const v1::DepthSource& source) {
  DepthObjectSource out;
  out.options = to_reconstruction_options(source.options(), "depth.options");
  require(source.views_size() >= 1 && source.views_size() <= 16,
          "depth.views: expected 1 to 16 views, got " + std::to_string(source.views_size()));
  for (int i = 0; i < source.views_size(); ++i) {
    const v1::DepthView& view = source.views(i);
    const std::string field = "depth.views[" + std::to_string(i) + "]";
    require(view.width() >= 1 && view.width() <= 8192 && view.height() >= 1 && view.height() <= 8192,
            field + ": width and height must be in [1, 8192], got " + std::to_string(view.width()) + " x " +
                std::to_string(view.height()));
    DepthView& out_view = out.views.emplace_back();
    out_view.width = static_cast<int>(view.width());
    out_view.height = static_cast<int>(view.height());
    out_view.depth.assign(view.depth().begin(), view.depth().end());
    out_view.intrinsics = {view.fx(), view.fy(), view.cx(), view.cy()};
    require(view.has_camera_pose(), field + ".camera_pose: required (X_WC, the camera in the world frame)");
    out_view.X_WC = to_isometry(view.camera_pose(), field + ".camera_pose");
    out_view.mask.assign(view.mask().begin(), view.mask().end());
  }
  require(source.has_crop_min() == source.has_crop_max(), "depth.crop_min, crop_max: set both or neither");
  if (source.has_crop_min()) {
    out.crop = AxisAlignedBox{to_position(source.crop_min(), "depth.crop_min"),
                              to_position(source.crop_max(), "depth.crop_max")};
    require((out.crop->lower.array() < out.crop->upper.array()).all(),
            "depth.crop_min: must be below crop_max on every axis");
  }
  return out;
}

}  // namespace

ObjectSource to_object_source(const v1::RegisterObjectRequest& request) {
  switch (request.source_case()) {
    case v1::RegisterObjectRequest::kPointCloud:
      require(request.convex_pieces_size() == 0, "convex_pieces: only for mesh objects");
      return to_point_cloud_source(request.point_cloud());
    case v1::RegisterObjectRequest::kDepth:
      require(request.convex_pieces_size() == 0, "convex_pieces: only for mesh objects");
      return to_depth_source(request.depth());
    case v1::RegisterObjectRequest::kMesh: {
      const v1::MeshSource& mesh = request.mesh();
      require(!mesh.data().empty(), "mesh.data: must not be empty");
      MeshObjectSource source;
      source.bytes = mesh.data();
      source.format = mesh.format();
      if (mesh.has_scale()) source.scale = in_range(mesh.scale(), kMinMeshScale, kMaxMeshScale, "mesh.scale", "");
      require(request.convex_pieces_size() <= 1024,
              "convex_pieces: at most 1024, got " + std::to_string(request.convex_pieces_size()));
      for (int i = 0; i < request.convex_pieces_size(); ++i) {
        const v1::MeshSource& piece = request.convex_pieces(i);
        const std::string field = "convex_pieces[" + std::to_string(i) + "]";
        require(!piece.data().empty(), field + ".data: must not be empty");
        MeshFileSource& out = source.convex_pieces.emplace_back();
        out.bytes = piece.data();
        out.format = piece.format();
        if (piece.has_scale()) {
          out.scale = in_range(piece.scale(), kMinMeshScale, kMaxMeshScale, field + ".scale", "");
        }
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
            return Primitive::sphere(to_dimension(p.sphere().radius(), "primitive.sphere.radius"));
          case v1::Primitive::kBox:
            return Primitive::box(to_dimensions(p.box().size(), "primitive.box.size"));
          case v1::Primitive::kCylinder:
            return Primitive::cylinder(to_dimension(p.cylinder().radius(), "primitive.cylinder.radius"),
                                       to_dimension(p.cylinder().length(), "primitive.cylinder.length"));
          case v1::Primitive::kCapsule:
            return Primitive::capsule(to_dimension(p.capsule().radius(), "primitive.capsule.radius"),
                                      to_dimension(p.capsule().length(), "primitive.capsule.length"));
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
  throw InputError("source: set one of mesh, primitive, point_cloud, depth");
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
  if (const PointCloudReport* cloud = model.point_cloud_report()) {
    v1::PointCloudReport* out = report->mutable_point_cloud();
    out->set_input_points(cloud->input_points);
    out->set_outliers_removed(cloud->outliers_removed);
    out->set_points_used(cloud->points_used);
    out->set_samples(cloud->samples);
    out->set_viewpoints(static_cast<std::uint32_t>(cloud->viewpoints));
    out->set_normals_estimated(cloud->normals_estimated);
    out->set_point_spacing(cloud->point_spacing);
    out->set_grid_cell(cloud->grid_cell);
    out->set_distance_median(cloud->distance_median);
    out->set_distance_p95(cloud->distance_p95);
    out->set_reconstruction_seconds(cloud->reconstruction_seconds);
    out->set_noise_estimate(cloud->noise_estimate);
  }
}

}  // namespace frogger::server
