#pragma once
// The robots shipped in assets/robots/<name>/ (<name>.urdf + <name>.hand.json).

#include <string>
#include <vector>

#include "robot/robot_model.hpp"

namespace frogger {

/// The assets directory: the environment variable FROGGER_ASSETS_DIR when set and non-empty,
/// otherwise the build's assets/ directory.
std::string assets_directory();

/// Names of the robots present in <assets>/robots (directories holding <name>.hand.json),
/// sorted. Empty when the directory does not exist.
std::vector<std::string> builtin_robot_names();

/// Loads <assets>/robots/<name>/<name>.hand.json and the URDF it names (default <name>.urdf).
/// Throws InputError for an unknown name, listing the available ones.
RobotModelPtr load_builtin_robot(const std::string& name);

}  // namespace frogger
