#pragma once
// What the remote subcommands share to talk about models with a frogger server: ids for robot
// and object specs (built-ins by name, everything else registered — registration is
// content-addressed, so repeating it is free), poses and configurations in the API's form, and
// results as JSON.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "frogger/client/client.hpp"
#include "object_spec.hpp"
#include "refine/refine_options.hpp"
#include "robot/robot_model.hpp"

namespace frogger::cli {

/// The server's id of a builtin robot name; InputError for anything else (register files with
/// Client::register_robot_files).
std::string remote_robot_id(Client& client, const std::string& spec);

/// The server's id of an object spec: a builtin name, a mesh file (registered with `scale`) or
/// a primitive spec such as sphere:0.04 (registered with its lengths times `scale`). `info`,
/// when given, receives the server's ObjectInfo (a builtin's is looked up).
std::string remote_object_id(Client& client, const std::string& spec, double scale,
                             v1::ObjectInfo* info = nullptr);

/// The server's id of the point cloud `cloud` names (the file read here, coordinates times
/// `scale`, with its viewpoints and grid resolution), registered for reconstruction there.
std::string remote_cloud_id(Client& client, const CloudSpec& cloud, double scale, v1::ObjectInfo* info = nullptr);

void fill_pose(const Eigen::Isometry3d& X, v1::Pose* pose);

/// The API's form of what the server needs of `options` to evaluate or draw saved grasps as they
/// were refined: the method, the table, the edge margin and the torque reference.
void fill_refine_options(const RefineOptions& options, bool on_table, v1::RefineOptions* out);

/// q in the API's canonical form: the floating base's rotation vector absolute,
/// R_WB = exp([ω]×), from q whose rotation vector is relative to R_ref (R_WB = exp([ω]×) R_ref).
std::vector<double> canonical_q(const RobotModel& robot, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref);

/// A message as JSON with the proto's field names (every field, defaults included).
nlohmann::json message_json(const google::protobuf::Message& message);

/// A GraspResult as JSON (message_json).
nlohmann::json grasp_result_json(const v1::GraspResult& result);

}  // namespace frogger::cli
