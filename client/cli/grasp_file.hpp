#pragma once
// Reads the grasps of a result file written by `frogger refine --json` (records under "trials",
// q relative to each record's R_ref) or by the remote mode (records under "results", q in the
// canonical form: base rotation vector absolute, i.e. R_ref = I). Shared by the commands that
// act on saved grasps (evaluate, simulate, render).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "refine/refine_options.hpp"

namespace frogger::cli {

/// One saved grasp (also what `frogger simulate` / `render` read, see sim_support.hpp).
struct SavedGrasp {
  int index = 0;                                    ///< trial or candidate index in the file
  bool feasible = false;                            ///< as recorded (false when absent)
  Eigen::VectorXd q;                                ///< robot's canonical order
  Eigen::Matrix3d R_ref = Eigen::Matrix3d::Identity();  ///< chart of q's base rotation
  double l_norm = 0.0;                              ///< m·l* as recorded (0 when absent)
  Eigen::Matrix3Xd contact_points_O;                ///< 3 × nc as recorded (empty when absent)
  Eigen::Matrix3Xd contact_normals_O;               ///< inward, 3 × nc
};

struct GraspFile {
  std::string robot;        ///< robot name (builtin) as written
  std::string object_spec;  ///< the --object the grasps were made for
  double scale = 1.0;
  double edge_margin = 0.0;  ///< options.edge_margin of `frogger refine` (m), 0 when absent
  /// options.torque_reference of `frogger refine` ("com" or "origin"); "origin" when absent
  /// (files written before the option took torques about the object origin).
  std::string torque_reference = "origin";
  std::string method = "frogger";
  std::vector<SavedGrasp> grasps;
};

/// Parses `document`; InputError naming `source` and the field for anything missing or malformed.
GraspFile parse_grasp_file(const nlohmann::json& document, const std::string& source);

/// Reads and parses the file at `path`.
GraspFile read_grasp_file(const std::string& path);

/// The options the file's grasps were refined with, to check or draw them as they were made:
/// `method` ("frogger" or "wu"; InputError otherwise), the file's edge margin and torque reference.
RefineOptions saved_refine_options(const GraspFile& file, const std::string& method);

}  // namespace frogger::cli
