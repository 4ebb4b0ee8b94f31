#pragma once
// The hand spec (<name>.hand.json): what a URDF does not say about a hand. Parsed and checked
// for its own structure here; names are resolved against the URDF by RobotModel.

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace frogger {

/// How the URDF root link is attached to the world.
enum class BaseType {
  kFloating,  ///< 6-DOF free base (q[0:6]), for a hand on its own
  kFixed,     ///< root link welded to the world at the identity pose, e.g. an arm on a table
};

const char* to_string(BaseType type);

struct FingertipSpec {
  std::string name;
  std::string link;
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  ///< c_i in the link frame (m)
  double radius = 0.0;                                       ///< fingertip sphere radius (m)
};

struct PalmSpec {
  std::string link;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();            ///< in the link frame (m)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();           ///< unit, link frame
  Eigen::Vector3d finger_direction = Eigen::Vector3d::UnitZ(); ///< unit, link frame
};

/// d_pen of a hand spec without "fingertip_penetration" (m): the paper's 3 mm.
inline constexpr double kDefaultFingertipPenetration = 3e-3;

struct HandSpec {
  std::string name;
  std::string urdf;  ///< URDF filename relative to the spec's directory ("" when absent)
  BaseType base = BaseType::kFloating;
  std::vector<FingertipSpec> fingertips;
  PalmSpec palm;
  std::vector<std::pair<std::string, double>> nominal_joints;  ///< sorted by joint name
  std::vector<std::pair<std::string, std::string>> ignore_collision_pairs;
  /// The refiner's default d_pen for this hand (m, in [0, 0.01]): how deep a fingertip link may
  /// sink into the object when a request does not say (RefineOptions::fingertip_penetration).
  /// A property of the tip's geometry; absent from the spec: 3 mm, the paper's value.
  double fingertip_penetration = kDefaultFingertipPenetration;
};

/// Parses the JSON text of a hand spec. `source` names it in error messages (a path or a
/// label). Throws InputError for malformed JSON, unknown or missing keys, wrong types,
/// non-finite numbers, non-positive radii, fingertip_penetration outside [0, 0.01] m and palm axes that are not unit and orthogonal.
HandSpec parse_hand_spec(const std::string& json_text, const std::string& source);

}  // namespace frogger
