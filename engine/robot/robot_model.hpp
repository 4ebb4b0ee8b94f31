#pragma once
// RobotModel: the immutable description of a hand (or arm + hand) built from a URDF and a hand
// spec. Shared read-only across threads; every computation keeps its own KinematicsData.
//
// Configuration layout (q ∈ R^nq):
//   floating base: q[0:3] = p_WB (m), q[3:6] = rotation vector ω with R_WB = exp([ω]×) R_ref,
//                  R_ref held in KinematicsData (see kinematics.hpp);
//   then one coordinate per non-fixed joint in canonical order: depth-first from the root
//   link, the child joints of a link in URDF document order (coordinate_names() lists them).
// Links and joints are stored in the same depth-first order, so a joint's parent link always
// precedes its child link and link 0 is the root.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "robot/hand_spec.hpp"
#include "robot/joint.hpp"
#include "robot/link.hpp"

namespace frogger {

class RobotModel;
using RobotModelPtr = std::shared_ptr<const RobotModel>;

/// Maps a URDF mesh filename (as written in the URDF) to the file's bytes; throws InputError
/// when there is no such mesh.
using MeshResolver = std::function<std::string(const std::string& filename)>;

/// A fingertip: one contact point c_i fixed on a distal link.
struct Fingertip {
  std::string name;
  int link = -1;
  Eigen::Vector3d p_LC = Eigen::Vector3d::Zero();  ///< contact point in the link frame (m)
  double radius = 0.0;                              ///< fingertip sphere radius (m)
};

/// The palm frame used by the initial-guess sampler, all in the frame of `link`.
struct PalmFrame {
  int link = -1;
  Eigen::Vector3d p_LO = Eigen::Vector3d::Zero();  ///< palm origin (m)
  Eigen::Vector3d normal_L = Eigen::Vector3d::UnitX();          ///< out of the palm, unit
  Eigen::Vector3d finger_direction_L = Eigen::Vector3d::UnitZ();  ///< along the fingers, unit
};

/// q_follower = multiplier · q_leader + offset, i.e. row q_f − m q_l − offset = 0.
struct CouplingConstraint {
  int follower_joint = -1;
  int leader_joint = -1;
  double multiplier = 1.0;
  double offset = 0.0;
};

class RobotModel {
 public:
  /// Number of base coordinates: 6 for a floating base, 0 for a fixed one.
  static constexpr int kFloatingBaseDofs = 6;
  /// Rotation-vector bound per component (rad). R_ref is reset to the initial guess of each
  /// computation, so no solve needs to turn more than π about any axis away from it; the bound
  /// also keeps |ω| ≤ π√3 < 2π, away from the parametrization's singularity.
  static constexpr double kBaseRotationBound = 3.14159265358979323846;

  /// Loads a URDF file and a hand spec file; meshes are resolved against the URDF's
  /// directory (or taken as absolute paths; package:// URIs are rejected). The spec's "urdf"
  /// key is not consulted here (load_builtin_robot uses it).
  static RobotModelPtr from_files(const std::string& urdf_path, const std::string& hand_spec_path);

  /// Builds a model from in-memory texts (e.g. bytes received by the server). `urdf_source` and
  /// `hand_spec_source` name the inputs in error messages.
  static RobotModelPtr from_strings(const std::string& urdf_text, const std::string& hand_spec_text,
                                    const MeshResolver& mesh_resolver,
                                    const std::string& urdf_source = "<urdf>",
                                    const std::string& hand_spec_source = "<hand spec>");

  const std::string& name() const { return name_; }
  BaseType base_type() const { return base_type_; }
  bool has_floating_base() const { return base_type_ == BaseType::kFloating; }
  int num_base_coordinates() const { return has_floating_base() ? kFloatingBaseDofs : 0; }
  int nq() const { return nq_; }

  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Link& link(int index) const { return links_.at(static_cast<size_t>(index)); }
  const Joint& joint(int index) const { return joints_.at(static_cast<size_t>(index)); }
  /// Throw InputError naming the unknown name.
  int link_index(const std::string& link_name) const;
  int joint_index(const std::string& joint_name) const;
  /// Coordinate of a non-fixed joint in q; throws InputError for unknown or fixed joints.
  int coordinate_index(const std::string& joint_name) const;

  /// One name per coordinate: "base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz"
  /// (floating base only), then the joint names in canonical order.
  const std::vector<std::string>& coordinate_names() const { return coordinate_names_; }
  /// Index into joints() of each coordinate, -1 for base coordinates.
  const std::vector<int>& coordinate_joints() const { return coordinate_joints_; }

  /// Position bounds. Base position ±∞; base rotation ±kBaseRotationBound; joints as in Joint.
  const Eigen::VectorXd& q_lower() const { return q_lower_; }
  const Eigen::VectorXd& q_upper() const { return q_upper_; }
  /// Velocity limits (URDF), +∞ for base coordinates and joints without one.
  const Eigen::VectorXd& velocity_limits() const { return velocity_limits_; }

  /// Coupling constraints from <mimic>: A q + b = 0, one row per mimic joint.
  const std::vector<CouplingConstraint>& couplings() const { return couplings_; }
  const Eigen::MatrixXd& coupling_A() const { return coupling_A_; }
  const Eigen::VectorXd& coupling_b() const { return coupling_b_; }

  const std::vector<Fingertip>& fingertips() const { return fingertips_; }
  const PalmFrame& palm() const { return palm_; }
  /// The hand spec's d_pen (m): the refiner's fingertip-penetration bound when a request sets none.
  double fingertip_penetration() const { return fingertip_penetration_; }
  /// Nominal pre-grasp configuration: base coordinates 0, named joints from the hand spec,
  /// unnamed mimic followers from their leader, other joints 0 clamped into their limits.
  const Eigen::VectorXd& nominal_q() const { return nominal_q_; }

  /// Candidate self-collision link pairs (i < j): links that both have geometry, except links
  /// on one rigid body (welded by fixed joints), bodies joined directly by a joint, and the
  /// spec's ignore_collision_pairs.
  const std::vector<std::pair<int, int>>& collision_pairs() const { return collision_pairs_; }
  int num_collision_shapes() const;

  /// Non-fatal findings while loading (e.g. a moving link without collision geometry).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  RobotModel() = default;
  friend class RobotModelBuilder;

  std::string name_;
  BaseType base_type_ = BaseType::kFloating;
  int nq_ = 0;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<std::string> coordinate_names_;
  std::vector<int> coordinate_joints_;
  Eigen::VectorXd q_lower_, q_upper_, velocity_limits_;
  std::vector<CouplingConstraint> couplings_;
  Eigen::MatrixXd coupling_A_;
  Eigen::VectorXd coupling_b_;
  std::vector<Fingertip> fingertips_;
  PalmFrame palm_;
  double fingertip_penetration_ = kDefaultFingertipPenetration;
  Eigen::VectorXd nominal_q_;
  std::vector<std::pair<int, int>> collision_pairs_;
  std::vector<std::string> warnings_;
  std::map<std::string, int> link_names_;
  std::map<std::string, int> joint_names_;
};

}  // namespace frogger
