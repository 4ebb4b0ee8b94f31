#pragma once
// Shared helpers of the robot tests: test data, the robots every test runs over, random
// configurations.

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robot/builtin_robots.hpp"
#include "robot/robot_model.hpp"

namespace frogger::test {

inline std::filesystem::path robot_test_data() { return FROGGER_ROBOT_TEST_DATA; }

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

/// A robot under test with the URDF text it came from (the KDL oracle parses the same text).
struct RobotUnderTest {
  std::string label;
  RobotModelPtr model;
  std::string urdf_text;
};

inline RobotUnderTest load_test_robot(const std::string& urdf, const std::string& spec) {
  const auto dir = robot_test_data();
  return {spec, RobotModel::from_files((dir / urdf).string(), (dir / spec).string()),
          read_text(dir / urdf)};
}

/// The hand-written test robots plus every built-in robot found in assets/robots at run time.
inline std::vector<RobotUnderTest> all_test_robots() {
  std::vector<RobotUnderTest> robots = {
      load_test_robot("chain.urdf", "chain_floating.hand.json"),
      load_test_robot("chain.urdf", "chain_fixed.hand.json"),
      load_test_robot("mimic.urdf", "mimic.hand.json"),
  };
  // The built-in robots are committed assets: without them the KDL and finite-difference tests
  // would silently cover only the toy robots above.
  const std::vector<std::string> builtin = builtin_robot_names();
  if (builtin.size() < 3) {
    throw std::runtime_error("all_test_robots: expected the 3 committed robots in " +
                             std::string(assets_directory()) + "/robots, found " +
                             std::to_string(builtin.size()));
  }
  for (const std::string& name : builtin) {
    const std::filesystem::path urdf =
        std::filesystem::path(assets_directory()) / "robots" / name / (name + ".urdf");
    robots.push_back({name, load_builtin_robot(name), read_text(urdf)});
  }
  return robots;
}

/// Uniform in the joint limits; base position in [-1, 1]^3 m, rotation vector in the box
/// [-π, π]^3 (its bounds).
inline Eigen::VectorXd random_configuration(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    double lo = model.q_lower()[i];
    double hi = model.q_upper()[i];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = -1.0;
      hi = 1.0;
    }
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

}  // namespace frogger::test
