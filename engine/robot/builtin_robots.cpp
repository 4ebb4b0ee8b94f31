#include "robot/builtin_robots.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "robot/hand_spec.hpp"

namespace frogger {
namespace {

std::filesystem::path robots_directory() {
  return std::filesystem::path(assets_directory()) / "robots";
}

}  // namespace

std::string assets_directory() {
  const char* override_dir = std::getenv("FROGGER_ASSETS_DIR");
  if (override_dir != nullptr && *override_dir != '\0') return override_dir;
  return FROGGER_ASSETS_DIR;
}

std::vector<std::string> builtin_robot_names() {
  std::vector<std::string> names;
  std::error_code error;
  const std::filesystem::path root = robots_directory();
  if (!std::filesystem::is_directory(root, error)) return names;
  for (const auto& entry : std::filesystem::directory_iterator(root, error)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory(error) &&
        std::filesystem::is_regular_file(entry.path() / (name + ".hand.json"), error)) {
      names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

RobotModelPtr load_builtin_robot(const std::string& name) {
  const std::vector<std::string> available = builtin_robot_names();
  if (std::find(available.begin(), available.end(), name) == available.end()) {
    std::string list;
    for (const std::string& n : available) list += (list.empty() ? "" : ", ") + n;
    throw InputError("unknown built-in robot '" + name + "' (available in " +
                     robots_directory().string() + ": " + (list.empty() ? "none" : list) + ")");
  }
  const std::filesystem::path directory = robots_directory() / name;
  const std::filesystem::path spec_path = directory / (name + ".hand.json");
  std::ifstream stream(spec_path);
  require(stream.good(), "cannot read hand spec file '" + spec_path.string() + "'");
  std::ostringstream text;
  text << stream.rdbuf();
  const HandSpec spec = parse_hand_spec(text.str(), spec_path.string());
  require(spec.name == name, spec_path.string() + ": hand spec 'name' is '" + spec.name +
                                 "', expected the directory name '" + name + "'");
  const std::string urdf = spec.urdf.empty() ? name + ".urdf" : spec.urdf;
  return RobotModel::from_files((directory / urdf).string(), spec_path.string());
}

}  // namespace frogger
