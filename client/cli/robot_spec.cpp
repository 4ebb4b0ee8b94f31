#include "robot_spec.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/hand_spec.hpp"

namespace frogger::cli {
namespace {

std::string prefixed(const std::string& prefix, const std::string& message) {
  return message.rfind(prefix, 0) == 0 ? message : prefix + ": " + message;
}

}  // namespace

RobotModelPtr load_robot_spec(const std::string& spec, const std::string& option) {
  try {
    require(!spec.empty(), "empty robot name");
    std::error_code error;
    if (!std::filesystem::is_regular_file(spec, error)) return load_builtin_robot(spec);
    std::ifstream stream(spec);
    require(stream.good(), "cannot read hand spec file '" + spec + "'");
    std::ostringstream text;
    text << stream.rdbuf();
    const HandSpec hand = parse_hand_spec(text.str(), spec);
    const std::string urdf = hand.urdf.empty() ? hand.name + ".urdf" : hand.urdf;
    const std::filesystem::path urdf_path = std::filesystem::path(spec).parent_path() / urdf;
    return RobotModel::from_files(urdf_path.string(), spec);
  } catch (const InputError& e) {
    throw InputError(prefixed(option, e.what()));
  }
}

RobotModelPtr load_robot_files(const std::string& urdf_path, const std::string& hand_spec_path) {
  try {
    return RobotModel::from_files(urdf_path, hand_spec_path);
  } catch (const InputError& e) {
    throw InputError(prefixed("--urdf/--hand", e.what()));
  }
}

}  // namespace frogger::cli
