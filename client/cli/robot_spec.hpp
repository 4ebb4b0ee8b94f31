#pragma once
// The robots the command line accepts: a builtin name ("allegro_rh", see builtin_robot_names()),
// the path of a hand spec (*.hand.json, its URDF resolved as load_builtin_robot() does), or an
// explicit URDF + hand spec pair.

#include <string>

#include "robot/robot_model.hpp"

namespace frogger::cli {

/// Loads a builtin robot by name or, when `spec` is an existing file, the hand spec at that path
/// with the URDF it names (default <name>.urdf), relative to the spec's directory. Throws
/// InputError prefixed with `option` for an unknown name or a bad file.
RobotModelPtr load_robot_spec(const std::string& spec, const std::string& option);

/// Loads a URDF with its hand spec; InputError prefixed with "--urdf/--hand".
RobotModelPtr load_robot_files(const std::string& urdf_path, const std::string& hand_spec_path);

}  // namespace frogger::cli
