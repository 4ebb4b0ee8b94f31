#include "remote_models.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/convex_piece_files.hpp"
#include "object_spec.hpp"
#include "robot/base_pose.hpp"
#include "robot/builtin_robots.hpp"

namespace frogger::cli {

std::string remote_robot_id(Client& client, const std::string& spec) {
  (void)client;  // built-ins are preloaded on every server
  const std::vector<std::string> builtins = builtin_robot_names();
  require(std::find(builtins.begin(), builtins.end(), spec) != builtins.end(),
          "--robot: remote mode takes a builtin robot name or --urdf with --hand, got '" + spec + "'");
  return spec;
}

namespace {

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), "cannot read '" + path.string() + "'");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void fill_mesh_source(const std::filesystem::path& path, double scale, v1::MeshSource* source) {
  source->set_data(file_bytes(path));
  std::string extension = path.extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  source->set_format(extension);
  source->set_scale(scale);
}

// A mesh file, with its convex decomposition when a collisions/ directory sits beside it (the
// server's physics check then collides the pieces, as `frogger simulate` does in-process).
std::string register_mesh_file(Client& client, const std::filesystem::path& path, double scale,
                               v1::ObjectInfo* info) {
  v1::RegisterObjectRequest request;
  fill_mesh_source(path, scale, request.mutable_mesh());
  const std::filesystem::path pieces = find_convex_pieces_directory(path);
  if (!pieces.empty()) {
    for (const std::filesystem::path& piece : convex_piece_files(pieces)) {
      fill_mesh_source(piece, scale, request.add_convex_pieces());
    }
  }
  return client.register_object(request, info);
}

}  // namespace

std::string remote_object_id(Client& client, const std::string& spec, double scale, v1::ObjectInfo* info) {
  require(scale > 0.0, "--scale: must be > 0");
  const std::vector<std::string> builtins = builtin_object_names();
  if (std::find(builtins.begin(), builtins.end(), spec) != builtins.end()) {
    require(scale == 1.0, "--scale: builtin objects are not scaled");
    if (info != nullptr) *info = client.get_object(spec);
    return spec;
  }
  if (std::filesystem::exists(spec)) return register_mesh_file(client, spec, scale, info);
  require(looks_like_primitive_spec(spec),
          "--object: '" + spec + "' is neither a builtin name, a file nor a primitive spec");
  (void)parse_primitive_spec(spec, "--object");  // validated here; the server builds its own
  const auto colon = spec.find(':');
  const std::string shape = spec.substr(0, colon);
  std::vector<double> n;
  std::stringstream rest(spec.substr(colon + 1));
  for (std::string token; std::getline(rest, token, ',');) n.push_back(scale * std::stod(token));
  v1::RegisterObjectRequest request;
  v1::Primitive* p = request.mutable_primitive();
  if (shape == "sphere") p->mutable_sphere()->set_radius(n.at(0));
  if (shape == "box") {
    p->mutable_box()->mutable_size()->set_x(n.at(0));
    p->mutable_box()->mutable_size()->set_y(n.at(1));
    p->mutable_box()->mutable_size()->set_z(n.at(2));
  }
  if (shape == "cylinder") {
    p->mutable_cylinder()->set_radius(n.at(0));
    p->mutable_cylinder()->set_length(n.at(1));
  }
  if (shape == "capsule") {
    p->mutable_capsule()->set_radius(n.at(0));
    p->mutable_capsule()->set_length(n.at(1));
  }
  if (shape == "ellipsoid") {
    p->mutable_ellipsoid()->mutable_semi_axes()->set_x(n.at(0));
    p->mutable_ellipsoid()->mutable_semi_axes()->set_y(n.at(1));
    p->mutable_ellipsoid()->mutable_semi_axes()->set_z(n.at(2));
  }
  return client.register_object(request, info);
}

std::string remote_cloud_id(Client& client, const CloudSpec& cloud, double scale, v1::ObjectInfo* info) {
  std::vector<std::array<double, 3>> viewpoints;
  for (const Eigen::Vector3d& v : parse_viewpoints(cloud)) viewpoints.push_back({v.x(), v.y(), v.z()});
  v1::ReconstructionOptions reconstruction;
  if (cloud.grid_resolution > 0) reconstruction.set_grid_resolution(static_cast<std::uint32_t>(cloud.grid_resolution));
  return client.register_point_cloud_file(cloud.path, scale, viewpoints, reconstruction, info);
}

void fill_pose(const Eigen::Isometry3d& X, v1::Pose* pose) {
  pose->mutable_position()->set_x(X.translation().x());
  pose->mutable_position()->set_y(X.translation().y());
  pose->mutable_position()->set_z(X.translation().z());
  const Eigen::Quaterniond q(X.rotation());
  pose->mutable_orientation()->set_w(q.w());
  pose->mutable_orientation()->set_x(q.x());
  pose->mutable_orientation()->set_y(q.y());
  pose->mutable_orientation()->set_z(q.z());
}

void fill_refine_options(const RefineOptions& options, bool on_table, v1::RefineOptions* out) {
  out->set_method(options.method == RefineMethod::kWu ? v1::METHOD_WU : v1::METHOD_FROGGER);
  out->set_table(on_table);
  if (options.edge_margin > 0.0) out->set_edge_margin(options.edge_margin);
  out->set_torque_reference(options.torque_reference == TorqueReference::kObjectOrigin
                                ? v1::TORQUE_REFERENCE_OBJECT_ORIGIN
                                : v1::TORQUE_REFERENCE_CENTER_OF_MASS);
}

std::vector<double> canonical_q(const RobotModel& robot, const Eigen::VectorXd& q_chart, const Eigen::Matrix3d& R_ref) {
  const Eigen::VectorXd q = absolute_q(robot, q_chart, R_ref);
  return {q.data(), q.data() + q.size()};
}

nlohmann::json message_json(const google::protobuf::Message& message) {
  std::string text;
  google::protobuf::util::JsonPrintOptions print_options;
  print_options.preserve_proto_field_names = true;
  print_options.always_print_primitive_fields = true;
  (void)google::protobuf::util::MessageToJsonString(message, &text, print_options);
  return nlohmann::json::parse(text);
}

nlohmann::json grasp_result_json(const v1::GraspResult& result) { return message_json(result); }

}  // namespace frogger::cli
