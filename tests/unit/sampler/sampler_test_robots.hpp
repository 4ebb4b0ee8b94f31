#pragma once
// Test helper: the builtin robots the sampler must handle. The assets are committed, so a
// robot missing from assets/robots fails its tests (load_builtin_robot's InputError names the
// robot and lists the available ones); it never skips them.

#include <string>

#include "robot/builtin_robots.hpp"

#define FROGGER_LOAD_ROBOT(var, name) const ::frogger::RobotModelPtr var = ::frogger::load_builtin_robot(name)
