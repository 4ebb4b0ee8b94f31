#pragma once
// Test helper: the builtin robots the sampler must handle. A robot whose assets are missing
// (no <name>.hand.json yet) is reported as nullptr so that its tests skip with a message.

#include <algorithm>
#include <string>

#include "robot/builtin_robots.hpp"

namespace frogger::testing {

inline RobotModelPtr load_robot_if_present(const std::string& name) {
  const auto names = builtin_robot_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) return nullptr;
  return load_builtin_robot(name);
}

}  // namespace frogger::testing

#define FROGGER_LOAD_ROBOT_OR_SKIP(var, name)                                                \
  const ::frogger::RobotModelPtr var = ::frogger::testing::load_robot_if_present(name);      \
  if (!(var)) GTEST_SKIP() << "builtin robot '" << (name) << "' is not in assets/robots"
